// Energy conservation of the integrator: a dense elastic granular gas in a box (no damping, no
// friction, no gravity), 10^5 steps; total energy (kinetic + elastic) must drift < 0.1 %.
// And with damping and friction on, kinetic + potential + elastic + dissipated stays constant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "dem/Simulation.hpp"

using namespace rockslide::dem;

namespace {

// n^3 spheres of radius ~0.5 mm (+-10 %) on a jittered lattice in a closed box of planes,
// random velocities.
void fillBox(Simulation& sim, int n, double spacing, double vmax, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double l = n * spacing;
    sim.addPlane(Vec3(0, 0, 0), Vec3(1, 0, 0), 1);
    sim.addPlane(Vec3(l, 0, 0), Vec3(-1, 0, 0), 1);
    sim.addPlane(Vec3(0, 0, 0), Vec3(0, 1, 0), 1);
    sim.addPlane(Vec3(0, l, 0), Vec3(0, -1, 0), 1);
    sim.addPlane(Vec3(0, 0, 0), Vec3(0, 0, 1), 1);
    sim.addPlane(Vec3(0, 0, l), Vec3(0, 0, -1), 1);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const Vec3 p = (Vec3(i, j, k) + Vec3::Constant(0.5)) * spacing + 0.02 * spacing * Vec3(u(rng), u(rng), u(rng));
                const auto id = sim.addParticle(p, 0.5e-3 * (1.0 + 0.1 * u(rng)), 2500.0);
                sim.velocities()[id] = vmax * Vec3(u(rng), u(rng), u(rng));
                sim.angularVelocities()[id] = 100.0 * Vec3(u(rng), u(rng), u(rng));
            }
}

}  // namespace

TEST(Energy, ElasticGasConservesEnergy) {
    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.timestepSafety = 0.05;
    Simulation sim(s);
    const ContactLaw law = ContactLaw::linear(1e3, 0.0, 0.0);  // no damping, no friction
    sim.setContactLaw(0, 0, law);
    sim.setContactLaw(0, 1, law);
    fillBox(sim, 6, 1.15e-3, 0.05, 7);  // 216 spheres, solid fraction ~0.34
    sim.run(0);  // first force evaluation: contact springs known
    const double e0 = sim.energy().total();
    double emin = e0, emax = e0;
    std::int64_t contacts = 0;
    sim.run(100000, [&](Simulation& m) {
        const double e = m.energy().total();
        emin = std::min(emin, e);
        emax = std::max(emax, e);
        contacts += static_cast<std::int64_t>(m.coordinationNumber() * 1000);
        return true;
    }, 1000);
    const double e1 = sim.energy().total();
    std::printf("elastic gas: %zu spheres, 1e5 steps, drift %.3e, band %.3e, mean Z %.3f\n", sim.size(),
                (e1 - e0) / e0, (emax - emin) / e0, contacts / 1000.0 / 100.0);
    EXPECT_LT(std::abs(e1 - e0) / e0, 1e-3);
    EXPECT_LT((emax - emin) / e0, 1e-3);
    EXPECT_GT(contacts, 0);  // it is a gas that collides, not free flight
}

TEST(Energy, DissipationIsAccountedFor) {
    SimulationSettings s;
    s.gravity = Vec3(0, 0, -9.81);
    s.timestepSafety = 0.02;
    Simulation sim(s);
    const ContactLaw law = ContactLaw::linear(1e3, 1e3, 0.4, 0.5);
    sim.setContactLaw(0, 0, law);
    sim.setContactLaw(0, 1, law);
    fillBox(sim, 5, 1.15e-3, 0.05, 11);
    sim.run(0);
    const double e0 = sim.energy().total();
    sim.run(40000);
    const EnergyReport e = sim.energy();
    std::printf("damped gas: kinetic %.3e elastic %.3e friction %.3e damping %.3e, balance error %.3e\n",
                e.kinetic(), e.elastic(), e.dissipatedFriction, e.dissipatedDamping, (e.total() - e0) / e0);
    EXPECT_GT(e.dissipatedFriction, 0.0);
    EXPECT_GT(e.dissipatedDamping, 0.0);
    EXPECT_LT(std::abs(e.total() - e0) / e0, 5e-3);
}
