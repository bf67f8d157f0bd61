// A cantilever of parallel-bonded spheres sagging under its own weight in the engine, against
// Timoshenko beam theory for the discrete chain (Euler-Bernoulli bending with EI = kn_bar I L0,
// plus shear V / (ks_bar A) per bond). Also: thread-count independence and checkpoint resume.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/Simulation.hpp"
#include "dem/bonds/ParallelBondModule.hpp"

using namespace rockslide::dem;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kCount = 12;        // particles 0 and 1 clamped, 2..11 free
constexpr double kRadius = 0.5;   // m
constexpr double kGap = 0.005;    // m, so the ordinary contacts never engage
constexpr double kDensity = 2700.0;
constexpr double kKn = 1e12, kKs = 0.8e12;  // N/m^3

struct Beam {
    std::unique_ptr<Simulation> sim;
    ParallelBondModule* bonds = nullptr;
};

Beam makeBeam(int threads) {
    SimulationSettings s;
    s.localDamping = 0.7;  // static equilibrium wanted: dynamic relaxation
    s.threads = threads;
    Beam b;
    b.sim = std::make_unique<Simulation>(s);
    const double pitch = 2 * kRadius + kGap;
    for (int i = 0; i < kCount; ++i) b.sim->addParticle(Vec3(i * pitch, 0, 0), kRadius, kDensity);
    b.sim->setContactLaw(0, 0, ContactLaw::linear(1e9, 1e9, 0.0));
    for (int i = 0; i < 2; ++i) {
        b.sim->setFixed(i, true);
        b.sim->setRotationLocked(i, true);
    }
    ParallelBondParams p;
    p.radiusMultiplier = 0.5;
    p.normalStiffness = kKn;
    p.shearStiffness = kKs;
    p.tensileStrength = 1e12;
    p.shearStrength = 1e12;
    auto module = std::make_unique<ParallelBondModule>(p);
    for (int i = 0; i + 1 < kCount; ++i) module->addBond(*b.sim, i, i + 1);
    b.bonds = module.get();
    b.sim->addModule(std::move(module));
    return b;
}

double predictedTipDeflection() {
    const double pitch = 2 * kRadius + kGap;
    const double rBar = 0.5 * kRadius;
    const double area = kPi * rBar * rBar, inertia = kPi * std::pow(rBar, 4) / 4;
    const double ei = kKn * inertia * pitch;  // moment per unit curvature of the chain
    const double weight = 4.0 / 3.0 * kPi * std::pow(kRadius, 3) * kDensity * 9.81;
    const double length = (kCount - 2) * pitch;  // root = particle 1
    double bending = 0.0, shear = 0.0;
    for (int i = 2; i < kCount; ++i) {
        const double s = (i - 1) * pitch;
        bending += weight * s * s * (3 * length - s) / (6 * ei);
        shear += weight * (i - 1) / (kKs * area);
    }
    return bending + shear;
}

}  // namespace

TEST(ParallelBondBeam, CantileverDeflectsAsBeamTheory) {
    Beam beam = makeBeam(1);
    beam.sim->run(60000);
    const double tip = -beam.sim->positions()[kCount - 1].z();
    const double expected = predictedTipDeflection();
    ASSERT_GT(expected, 1e-4);
    EXPECT_NEAR(tip, expected, 0.10 * expected) << "tip " << tip << " m, theory " << expected << " m";
    std::printf("cantilever tip deflection %.6g m, Timoshenko chain theory %.6g m\n", tip, expected);
    // At rest: nothing left moving.
    EXPECT_LT(beam.sim->velocities()[kCount - 1].norm(), 1e-3 * expected / beam.sim->timestep());
    EXPECT_EQ(beam.bonds->bonds().brokenCount(), 0u);
    EXPECT_GT(beam.bonds->energy().elastic, 0.0);
}

TEST(ParallelBondBeam, SameResultForAnyThreadCountAndAfterCheckpoint) {
    Beam one = makeBeam(1), two = makeBeam(2);
    one.sim->run(1000);
    two.sim->run(1000);
    for (int i = 0; i < kCount; ++i) ASSERT_EQ(one.sim->positions()[i], two.sim->positions()[i]);

    const auto path = std::filesystem::temp_directory_path() / "rockslide_bond_beam.ckpt";
    one.sim->saveCheckpoint(path);
    one.sim->run(500);
    Beam resumed = makeBeam(1);
    resumed.sim->loadCheckpoint(path);
    resumed.sim->run(500);
    for (int i = 0; i < kCount; ++i) ASSERT_EQ(one.sim->positions()[i], resumed.sim->positions()[i]);
    EXPECT_EQ(one.bonds->bonds().bond(3).shearForce, resumed.bonds->bonds().bond(3).shearForce);
    std::filesystem::remove(path);
}
