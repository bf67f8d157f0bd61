// Chung & Ooi (2011), "Benchmark tests for verifying discrete element modelling codes at
// particle impact level", Granular Matter 13:643-656, tests 1-4.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "dem/Simulation.hpp"

using namespace rockslide::dem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Impact {
    double maxOverlap = 0.0, maxForce = 0.0, contactTime = 0.0;
};

// Hertz theory for a head-on impact at relative speed v (Johnson 1985, sec. 11.4):
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) delta_max^(3/2),
// t_c = 2.9432 delta_max / v  (the integral of the Hertz oscillator).
Impact hertzTheory(double eStar, double rStar, double mStar, double v) {
    Impact t;
    t.maxOverlap = std::pow(15.0 * mStar * v * v / (16.0 * eStar * std::sqrt(rStar)), 0.4);
    t.maxForce = 4.0 / 3.0 * eStar * std::sqrt(rStar) * std::pow(t.maxOverlap, 1.5);
    t.contactTime = 2.94320 * t.maxOverlap / v;
    return t;
}

double sphereMass(double r, double rho) { return 4.0 / 3.0 * std::numbers::pi * r * r * r * rho; }

SimulationSettings noGravity(double dt) {
    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.timestep = dt;
    s.guardInterval = 0;
    return s;
}

// Test 1: two identical spheres approaching at +-10 m/s.
Impact twoSpheres(double e, double nu, double rho) {
    const double r = 0.01, v = 10.0;
    Simulation sim(noGravity(2e-8));
    sim.setContactLaw(0, 0, ContactLaw::hertzMindlin(e, nu, e, nu, 0.0));
    sim.addParticle(Vec3(-r - 1e-6, 0, 0), r, rho);
    sim.addParticle(Vec3(r + 1e-6, 0, 0), r, rho);
    sim.velocities()[0] = Vec3(v, 0, 0);
    sim.velocities()[1] = Vec3(-v, 0, 0);
    Impact m;
    int touching = 0;
    sim.run(20000, [&](Simulation& s) {
        const double d = 2 * r - (s.positions()[1] - s.positions()[0]).norm();
        if (d > 0) {
            ++touching;
            m.maxOverlap = std::max(m.maxOverlap, d);
            m.maxForce = std::max(m.maxForce, s.forces()[0].norm());
        }
        return !(touching > 0 && d < 0);
    }, 1);
    m.contactTime = touching * 2e-8;
    return m;
}

// Test 2: a sphere onto a rigid plane (or a mesh) at 0.2 m/s.
Impact sphereOnWall(double e, double nu, double rho, bool mesh) {
    const double r = 0.1, v = 0.2;
    const double dt = 1e-7;
    Simulation sim(noGravity(dt));
    sim.setContactLaw(0, 0, ContactLaw::hertzMindlin(e, nu, e, nu, 0.0));
    sim.setContactLaw(0, 1, ContactLaw::hertzMindlin(e, nu, kInf, 0.0, 0.0));
    if (mesh) {
        WallMesh m;
        m.vertices = {Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0)};
        m.triangles = {{0, 1, 2}, {0, 2, 3}};
        m.surfaceIds = {0, 0};
        sim.setWallMesh(m);
        sim.setSurfaceMaterial(0, 1);
    } else {
        sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), 1);
    }
    sim.addParticle(Vec3(0.1234, -0.05, r + 1e-7), r, rho);  // off-centre: on the diagonal's side
    sim.velocities()[0] = Vec3(0, 0, -v);
    Impact m;
    int touching = 0;
    sim.run(100000, [&](Simulation& s) {
        const double d = r - s.positions()[0].z();
        if (d > 0) {
            ++touching;
            m.maxOverlap = std::max(m.maxOverlap, d);
            m.maxForce = std::max(m.maxForce, s.forces()[0].norm());
        }
        return !(touching > 0 && d < 0);
    }, 1);
    m.contactTime = touching * dt;
    return m;
}

void expectWithin(double value, double expected, double rel, const char* what) {
    EXPECT_NEAR(value / expected, 1.0, rel) << what << ": " << value << " vs " << expected;
}

}  // namespace

TEST(ChungOoi, Test1TwoSpheresHertz) {
    struct Case { const char* name; double e, nu, rho, overlap, force, time; };
    for (const Case& c : {Case{"glass", 48e9, 0.20, 2800, 274e-6, 10.7e3, 40e-6},
                          Case{"limestone", 20e9, 0.25, 2500, 368e-6, 7.1e3, 54e-6}}) {
        const double r = 0.01;
        const double eStar = c.e / (2 * (1 - c.nu * c.nu));
        const Impact th = hertzTheory(eStar, r / 2, sphereMass(r, c.rho) / 2, 20.0);
        const Impact m = twoSpheres(c.e, c.nu, c.rho);
        std::printf("test1 %s: overlap %.4g (theory %.4g) force %.4g (%.4g) time %.4g (%.4g)\n", c.name,
                    m.maxOverlap, th.maxOverlap, m.maxForce, th.maxForce, m.contactTime, th.contactTime);
        expectWithin(m.maxOverlap, th.maxOverlap, 0.01, "max overlap");
        expectWithin(m.maxForce, th.maxForce, 0.01, "max force");
        expectWithin(m.contactTime, th.contactTime, 0.01, "contact time");
        // The published figures (3 significant digits).
        expectWithin(m.maxOverlap, c.overlap, 0.01, "published overlap");
        expectWithin(m.maxForce, c.force, 0.01, "published force");
        expectWithin(m.contactTime, c.time, 0.015, "published contact time");
    }
}

TEST(ChungOoi, Test2SphereOnRigidWall) {
    struct Case { const char* name; double e, nu, rho, overlap, force, time; };
    for (bool mesh : {false, true})
        for (const Case& c : {Case{"Al alloy", 70e9, 0.30, 2699, 49.7e-6, 11.4e3, 732e-6},
                              Case{"Mg alloy", 40e9, 0.35, 1800, 52.1e-6, 7.2e3, 767e-6}}) {
            const double r = 0.1;
            const double eStar = c.e / (1 - c.nu * c.nu);
            const Impact th = hertzTheory(eStar, r, sphereMass(r, c.rho), 0.2);
            const Impact m = sphereOnWall(c.e, c.nu, c.rho, mesh);
            std::printf("test2 %s %s: overlap %.4g (theory %.4g) force %.4g (%.4g) time %.4g (%.4g)\n",
                        c.name, mesh ? "mesh" : "plane", m.maxOverlap, th.maxOverlap, m.maxForce,
                        th.maxForce, m.contactTime, th.contactTime);
            expectWithin(m.maxOverlap, th.maxOverlap, 0.01, "max overlap");
            expectWithin(m.maxForce, th.maxForce, 0.01, "max force");
            expectWithin(m.contactTime, th.contactTime, 0.01, "contact time");
            expectWithin(m.maxOverlap, c.overlap, 0.01, "published overlap");
            expectWithin(m.maxForce, c.force, 0.015, "published force");
            expectWithin(m.contactTime, c.time, 0.01, "published contact time");
        }
}

namespace {
// Normal (and oblique) impact of a sphere R = 2.5 mm on a rigid plane; returns the rebound
// velocity and angular velocity once the contact has ended.
std::pair<Vec3, Vec3> impactOnPlane(const ContactLaw& wallLaw, double rho, const Vec3& v0, double dt) {
    const double r = 2.5e-3;
    Simulation sim(noGravity(dt));
    sim.setContactLaw(0, 0, wallLaw);
    sim.setContactLaw(0, 1, wallLaw);
    sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), 1);
    sim.addParticle(Vec3(0, 0, r + 1e-7), r, rho);
    sim.velocities()[0] = v0;
    bool touched = false;
    sim.run(400000, [&](Simulation& s) {
        const bool t = s.positions()[0].z() < r;
        if (t) touched = true;
        return !(touched && !t);
    }, 1);
    return {sim.velocities()[0], sim.angularVelocities()[0]};
}
}  // namespace

TEST(ChungOoi, Test3NormalRestitution) {
    struct Mat { const char* name; double e, nu, rho; };
    for (const Mat& mat : {Mat{"Al2O3", 380e9, 0.23, 4000}, Mat{"cast iron", 100e9, 0.25, 7000}}) {
        const double r = 2.5e-3, m = sphereMass(r, mat.rho);
        for (double e : {0.2, 0.4, 0.6, 0.8, 1.0}) {
            // Hertz-Mindlin with the calibrated Tsuji-form dashpot.
            const ContactLaw hm = ContactLaw::hertzMindlin(mat.e, mat.nu, kInf, 0.0, 0.0, e);
            const auto [vh, wh] = impactOnPlane(hm, mat.rho, Vec3(0, 0, -3.9), 2e-9);
            // Linear spring-dashpot, stiffness giving the same contact time scale.
            const double kn = 1e7;
            const ContactLaw lin = ContactLaw::linear(kn, 0.0, 0.0, e);
            const double dt = 0.01 * std::sqrt(m / kn);
            const auto [vl, wl] = impactOnPlane(lin, mat.rho, Vec3(0, 0, -3.9), dt);
            std::printf("test3 %s e=%.1f: Hertz %.5f linear %.5f (expected %.5f m/s)\n", mat.name, e,
                        vh.z(), vl.z(), e * 3.9);
            EXPECT_NEAR(vh.z() / (e * 3.9), 1.0, 0.02) << mat.name << " Hertz e=" << e;
            EXPECT_NEAR(vl.z() / (e * 3.9), 1.0, 0.01) << mat.name << " linear e=" << e;
        }
    }
}

TEST(ChungOoi, Test4ObliqueImpact) {
    const double e = 0.98, mu = 0.092, r = 2.5e-3, v = 3.9;
    const ContactLaw hm = ContactLaw::hertzMindlin(380e9, 0.23, kInf, 0.0, mu, e);
    int sliding = 0;
    double prevSpin = -1.0;
    for (double angle = 5.0; angle <= 85.0; angle += 5.0) {
        const double th = angle * std::numbers::pi / 180.0;
        const double vn = v * std::cos(th), vt = v * std::sin(th);
        const auto [v1, w1] = impactOnPlane(hm, 4000, Vec3(vt, 0, -vn), 2e-9);
        const double spin = w1.y() * r;  // rolling sense for motion along +x
        const double vtSliding = vt - mu * (1 + e) * vn, spinSliding = 2.5 * mu * (1 + e) * vn;
        std::printf("test4 %2.0f deg: vt' %.5f  R w %.5f  (sliding theory %.5f, %.5f)\n", angle,
                    v1.x(), spin, vtSliding, spinSliding);
        if (vt / vn > 3.5 * mu * (1 + e) * 1.05) {
            // Gross sliding throughout the contact: rigid-body impulse theory.
            ++sliding;
            EXPECT_NEAR(v1.x() / vtSliding, 1.0, 0.01) << angle << " deg";
            EXPECT_NEAR(spin / spinSliding, 1.0, 0.01) << angle << " deg";
        } else {
            // Sticking/microslip regime (Chung & Ooi fig. 9-10): friction takes less than the
            // full mu (1+e) vn, so the tangential rebound is above the sliding value and the
            // spin below it, and the spin grows with the incidence angle.
            EXPECT_GT(v1.x(), vtSliding - 1e-3 * vt) << angle << " deg";
            EXPECT_LT(spin, spinSliding * (1 + 1e-3)) << angle << " deg";
            EXPECT_GT(spin, prevSpin) << angle << " deg";
            prevSpin = spin;
        }
    }
    EXPECT_EQ(sliding, 11);
}
