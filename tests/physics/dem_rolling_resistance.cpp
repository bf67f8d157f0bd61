// Rolling resistance (ContactLaw::rollingFriction, constant directional torque mu_r R* |Fn|):
//  - a sphere rolling on a flat plane decelerates at 5/7 mu_r g and comes to rest at
//    v0^2 / (2 * 5/7 mu_r g), then stays there (no oscillation);
//  - on an incline it stays at rest while tan(theta) < mu_r, and rolls down at
//    5/7 g (sin(theta) - mu_r cos(theta)) when tan(theta) > mu_r;
//  - between two spheres the torques are mu_r R* |Fn|, opposite and opposing the relative spin;
//  - mu_r = 0 is free rolling (a sphere on a flat plane keeps its speed).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dem/Simulation.hpp"

using namespace rockslide::dem;

namespace {

constexpr double kR = 0.05, kRho = 2500.0, kG = 9.81, kKn = 1e7;
const double kMass = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * kRho;

ContactLaw law(double mu, double muR) {
    ContactLaw l = ContactLaw::linear(kKn, kKn, mu, 0.3);
    l.rollingFriction = muR;
    return l;
}

// A sphere on a plane through the origin inclined by theta about y (downslope = +x').
struct Incline {
    Simulation sim;
    Vec3 n, down;
    explicit Incline(double theta, double mu, double muR, double dt) : sim(settings(dt)) {
        sim.setContactLaw(0, 0, law(mu, muR));
        sim.setContactLaw(0, 1, law(mu, muR));
        n = Vec3(std::sin(theta), 0, std::cos(theta));
        down = Vec3(std::cos(theta), 0, -std::sin(theta));
        sim.addPlane(Vec3::Zero(), n, 1);
        const double delta0 = kMass * kG * std::cos(theta) / kKn;
        sim.addParticle((kR - delta0) * n, kR, kRho);
    }
    static SimulationSettings settings(double dt) {
        SimulationSettings s;
        s.timestep = dt;
        s.guardInterval = 0;
        return s;
    }
    double along() const { return sim.positions()[0].dot(down); }
    double speed() const { return sim.velocities()[0].dot(down); }
};

// Least-squares slope of v(t).
double slope(const std::vector<double>& t, const std::vector<double>& v) {
    double st = 0, sv = 0, stt = 0, stv = 0;
    const double n = static_cast<double>(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) {
        st += t[k];
        sv += v[k];
        stt += t[k] * t[k];
        stv += t[k] * v[k];
    }
    return (n * stv - st * sv) / (n * stt - st * st);
}

}  // namespace

TEST(RollingResistance, SphereRollingOnAPlaneDeceleratesAtFiveSeventhsMuRGAndStops) {
    const double muR = 0.1, v0 = 1.0;
    Incline c(0.0, 0.5, muR, 2e-5);
    c.sim.velocities()[0] = v0 * c.down;
    c.sim.angularVelocities()[0] = c.n.cross(c.down) * (v0 / kR);  // rolling without slip
    const double a = 5.0 / 7.0 * muR * kG;
    const double tStop = v0 / a, sStop = v0 * v0 / (2 * a);
    const double x0 = c.along();
    std::vector<double> ts, vs;
    double slipMax = 0;
    c.sim.run(static_cast<std::int64_t>(0.8 * tStop / 2e-5), [&](Simulation& s) {
        if (s.time() > 0.05) {
            ts.push_back(s.time());
            vs.push_back(c.speed());
            const Vec3 contactV = s.velocities()[0] + s.angularVelocities()[0].cross(-kR * c.n);
            slipMax = std::max(slipMax, contactV.norm());
        }
        return true;
    }, 50);
    EXPECT_NEAR(-slope(ts, vs), a, 0.01 * a) << "deceleration of a rolling sphere, 5/7 mu_r g";
    EXPECT_LT(slipMax, 1e-3 * v0) << "it rolls without slipping";
    // Run to well past the analytic stop: it stops at the analytic distance and stays.
    c.sim.runUntil(1.5 * tStop);
    EXPECT_NEAR(c.along() - x0, sStop, 0.01 * sStop);
    const double xStop = c.along();
    double vMax = 0;
    c.sim.run(50000, [&](Simulation& s) {
        vMax = std::max(vMax, s.velocities()[0].norm());
        return true;
    }, 10);
    EXPECT_LT(vMax, 1e-4) << "at rest after stopping (no oscillation of the rolling torque)";
    EXPECT_LT(std::abs(c.along() - xStop), 1e-6) << "no creep on a flat plane";
}

TEST(RollingResistance, FreeRollingKeepsItsSpeed) {
    Incline c(0.0, 0.5, 0.0, 2e-5);
    c.sim.velocities()[0] = 1.0 * c.down;
    c.sim.angularVelocities()[0] = c.n.cross(c.down) * (1.0 / kR);
    c.sim.run(50000);
    EXPECT_NEAR(c.speed(), 1.0, 1e-4);
}

TEST(RollingResistance, SphereOnAnInclineStaysAtRestWhileTanThetaBelowMuR) {
    // Held up to the creep of the one-step lag of the capped type-A torque (see rollingTorque):
    // the unbalanced torque r m g sin(theta) spins the sphere by dt x that / I each step, so it
    // creeps at v = 5/2 g sin(theta) dt, which vanishes with the timestep. A freely rolling
    // sphere would go 5/7 g sin(theta) t^2 / 2 = 3.6 m in these 2 s.
    const double muR = 0.3;
    const double theta = 15.0 * std::numbers::pi / 180.0;  // tan = 0.268 < 0.3
    double creep[2];
    for (int k = 0; k < 2; ++k) {
        const double dt = k == 0 ? 2e-5 : 1e-5;
        Incline c(theta, 0.5, muR, dt);
        const double x0 = c.along();
        double vMax = 0;
        c.sim.run(static_cast<std::int64_t>(2.0 / dt), [&](Simulation& s) {
            if (s.time() > 0.5) vMax = std::max(vMax, s.velocities()[0].norm());
            return true;
        }, 10);
        const double vCreep = 2.5 * kG * std::sin(theta) * dt;
        EXPECT_LT(vMax, 1.05 * vCreep) << "dt " << dt << ": no more than the creep, no acceleration";
        EXPECT_LT(std::abs(c.along() - x0), 2.0 * 1.05 * vCreep) << "dt " << dt;
        creep[k] = vMax;
    }
    EXPECT_NEAR(creep[1] / creep[0], 0.5, 0.05) << "the creep is proportional to the timestep";
}

TEST(RollingResistance, SphereOnASteeperInclineRollsAtTheReducedAcceleration) {
    const double muR = 0.2;
    const double theta = 20.0 * std::numbers::pi / 180.0;  // tan = 0.364 > 0.2
    Incline c(theta, 0.5, muR, 2e-5);
    std::vector<double> ts, vs;
    c.sim.run(25000, [&](Simulation& s) {
        if (s.time() > 0.1) {
            ts.push_back(s.time());
            vs.push_back(c.speed());
        }
        return true;
    }, 50);
    const double a = 5.0 / 7.0 * kG * (std::sin(theta) - muR * std::cos(theta));
    EXPECT_NEAR(slope(ts, vs), a, 0.01 * a);
}

TEST(RollingResistance, PairTorquesAreOppositeAndOpposeTheRelativeSpin) {
    SimulationSettings set;
    set.timestep = 1e-6;
    set.gravity = Vec3::Zero();
    set.guardInterval = 0;
    Simulation sim(set);
    ContactLaw l = ContactLaw::linear(kKn, 0.0, 0.0, 1.0);  // no shear force: torque = rolling only
    const double muR = 0.2;
    l.rollingFriction = muR;
    sim.setContactLaw(0, 0, l);
    const double r2 = 0.03, overlap = 1e-4;
    sim.addParticle(Vec3::Zero(), kR, kRho);
    sim.addParticle(Vec3(kR + r2 - overlap, 0, 0), r2, kRho);
    sim.angularVelocities()[0] = Vec3(0.3, 2.0, 0.0);  // 0.3 rad/s twist (n = x) is not resisted
    sim.angularVelocities()[1] = Vec3(0.0, -1.0, 0.5);
    sim.run(1);
    const double rEff = kR * r2 / (kR + r2);
    const double fn = std::abs(sim.forces()[0].x());
    ASSERT_GT(fn, 0.9 * kKn * overlap);
    const Vec3 t0 = sim.torques()[0], t1 = sim.torques()[1];
    EXPECT_EQ(t0, Vec3(-t1)) << "Newton's third law for the couple, bit for bit";
    EXPECT_NEAR(t0.norm(), muR * rEff * fn, 1e-9 * muR * rEff * fn);
    EXPECT_NEAR(t0.x(), 0.0, 1e-12) << "no resistance to twisting about the contact normal";
    // Opposes the relative rolling spin (w0 - w1) projected on the tangent plane: (0, 3, -0.5).
    const Vec3 roll(0.0, 3.0, -0.5);
    EXPECT_NEAR(t0.normalized().dot(-roll.normalized()), 1.0, 1e-6);
}

TEST(RollingResistance, NegativeCoefficientIsRejected) {
    ContactLaw l = ContactLaw::linear(kKn, kKn, 0.3);
    l.rollingFriction = -0.1;
    EXPECT_THROW(l.validate(), std::exception);
}
