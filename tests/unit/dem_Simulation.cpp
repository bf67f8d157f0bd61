// Simulation: bit-identical results for any thread count, checkpoint/resume bit-identity,
// guard rails, neighbour pairs, fixed particles, missing laws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "dem/Simulation.hpp"
#include "dem/bonds/ParallelBondModule.hpp"
#include "dem/Errors.hpp"
#include "tests/support/GridMesh.hpp"

using namespace rockslide;
using namespace rockslide::dem;

namespace {

// A small avalanche: 3000 polydisperse spheres falling onto a bumpy triangulated slope with
// side planes; linear contacts, friction, damping: all code paths (pairs, faces, edges,
// vertices, planes, rebuilds).
std::unique_ptr<Simulation> makeAvalanche(int threads) {
    SimulationSettings s;
    s.threads = threads;
    s.timestepSafety = 0.2;
    s.guardInterval = 10;
    s.reorderInterval = 37;  // the engine's spatial sort runs within these tests' few hundred steps
    auto sim = std::make_unique<Simulation>(s);
    ContactLaw law = ContactLaw::linear(1e5, 5e4, 0.4, 0.3);
    ContactLaw wall = ContactLaw::linear(1e5, 5e4, 0.3, 0.3);
    sim->setContactLaw(0, 0, law);
    sim->setContactLaw(0, 1, wall);
    sim->setContactLaw(0, 2, wall);
    const WallMesh m = rockslide::testing::gridMesh(
        30, 10, [](int i, int j) { return Vec3(i * 0.2, j * 0.2, -0.35 * i * 0.2 + 0.03 * std::sin(i * 1.3 + j * 0.7)); },
        false, [](int i, int) { return i < 15 ? 0 : 1; });
    sim->setWallMesh(m);
    sim->setSurfaceMaterial(0, 1);
    sim->setSurfaceMaterial(1, 2);
    sim->addPlane(Vec3(0, 0, 0), Vec3(0, 1, 0), 1);
    sim->addPlane(Vec3(0, 2, 0), Vec3(0, -1, 0), 1);
    // A dense two-layer block just above the slope, thrown down onto it.
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int layer = 0; layer < 2; ++layer)
        for (int iy = 0; iy < 50; ++iy)
            for (int ix = 0; ix < 31; ++ix) {
                const double x = 0.1 + 0.036 * ix + 0.018 * layer, y = 0.05 + 0.036 * iy;
                const Vec3 p(x, y, -0.35 * x + 0.06 + 0.034 * layer);
                const auto id = sim->addParticle(p, 0.014 + 0.006 * u(rng), 2600.0);
                sim->velocities()[id] = Vec3(0.5, 0.0, -2.0);
            }
    return sim;
}

// One thread, no gravity, the given skin; particle-particle law 0-0 and wall law 0-1.
std::unique_ptr<Simulation> weightlessWithWallLaw(double skin) {
    SimulationSettings st;
    st.threads = 1;
    st.gravity = Vec3::Zero();
    st.timestepSafety = 0.2;
    st.skin = skin;
    auto c = std::make_unique<Simulation>(st);
    c->setContactLaw(0, 0, ContactLaw::linear(1e5, 5e4, 0.4, 0.5));
    c->setContactLaw(0, 1, ContactLaw::linear(1e5, 5e4, 0.3, 0.5));
    return c;
}

bool bitEqual(std::span<const Vec3> a, std::span<const Vec3> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(Simulation, ResultsIdenticalForAnyThreadCount) {
    auto a = makeAvalanche(1);
    auto b = makeAvalanche(2);
    auto c = makeAvalanche(3);
    for (auto* s : {a.get(), b.get(), c.get()}) s->run(400);
    ASSERT_GT(a->coordinationNumber(), 0.25);  // a contact phase was reached
    ASSERT_GT(a->wallContactCount(), 100u);
    EXPECT_TRUE(bitEqual(a->positions(), b->positions()));
    EXPECT_TRUE(bitEqual(a->positions(), c->positions()));
    EXPECT_TRUE(bitEqual(a->velocities(), b->velocities()));
    EXPECT_TRUE(bitEqual(a->angularVelocities(), c->angularVelocities()));
    EXPECT_EQ(a->energy().dissipatedFriction, c->energy().dissipatedFriction);
    EXPECT_EQ(a->energy().dissipatedDamping, b->energy().dissipatedDamping);
}

// The lists only decide which pairs and triangles are tested, never a force: a run must give
// the same bits whether they are rebuilt almost every step (tiny skin) or rarely (a wide skin,
// where the moving-together test of the rebuild decides). A too lax rebuild test misses a
// contact and fails this.
TEST(Simulation, ResultsDoNotDependOnTheSkin) {
    std::vector<std::unique_ptr<Simulation>> runs;
    for (double skin : {1e-4, 0.004, 0.03}) {
        auto s = makeAvalanche(1);
        s->settings().skin = skin;
        s->run(400);
        runs.push_back(std::move(s));
    }
    ASSERT_GT(runs[0]->coordinationNumber(), 0.25);
    EXPECT_GT(runs[0]->neighbourRebuilds(), 4 * runs[2]->neighbourRebuilds());
    for (std::size_t k = 1; k < runs.size(); ++k) {
        EXPECT_TRUE(bitEqual(runs[0]->positions(), runs[k]->positions())) << k;
        EXPECT_TRUE(bitEqual(runs[0]->angularVelocities(), runs[k]->angularVelocities())) << k;
        EXPECT_EQ(runs[0]->energy().dissipatedFriction, runs[k]->energy().dissipatedFriction) << k;
    }
    // Particles streaming along x at 3 m/s, with end walls (triangles) at x = -0.08 and 2.08,
    // more than the skin away from every particle at the start. (a) Counter-streaming (each
    // +-3 m/s at random): pairs close at twice a particle's speed from every gap, and the pair
    // test must call the rebuild. (b) All at +3 m/s: the particles keep their gaps, and only
    // the wall test can call the rebuild before one reaches the wall.
    for (bool counter : {true, false}) {
        std::vector<std::unique_ptr<Simulation>> streams;
        for (double skin : {1e-4, 0.03}) {
            auto c = weightlessWithWallLaw(skin);
            WallMesh ends;
            for (double xw : {-0.08, 2.08}) {
                const auto v0 = static_cast<std::int32_t>(ends.vertices.size());
                for (double z : {-0.1, 0.35})
                    for (double y : {-0.1, 0.35}) ends.vertices.emplace_back(xw, y, z);
                ends.triangles.push_back({v0, v0 + 1, v0 + 3});
                ends.triangles.push_back({v0, v0 + 3, v0 + 2});
                ends.surfaceIds.insert(ends.surfaceIds.end(), {0, 0});
            }
            c->setWallMesh(ends);
            c->setSurfaceMaterial(0, 1);
            std::mt19937_64 rng(7);
            std::uniform_real_distribution<double> u(0.0, 1.0);
            for (int iz = 0; iz < 5; ++iz)
                for (int iy = 0; iy < 5; ++iy)
                    for (int ix = 0; ix < 40; ++ix) {
                        if (u(rng) < 0.5) continue;
                        const Vec3 p(0.05 * ix + 0.02 * u(rng), 0.05 * iy + 0.02 * u(rng), 0.05 * iz + 0.02 * u(rng));
                        const auto id = c->addParticle(p, 0.012, 2600.0);
                        c->velocities()[id] = Vec3(!counter || u(rng) < 0.5 ? 3.0 : -3.0, 0.0, 0.0);
                    }
            c->run(1500);
            streams.push_back(std::move(c));
        }
        double xMin = 1.0, xMax = 1.0;
        for (const Vec3& p : streams[0]->positions()) {
            xMin = std::min(xMin, p.x());
            xMax = std::max(xMax, p.x());
        }
        ASSERT_GT(xMax, 2.0) << counter;  // some reached a wall ...
        ASSERT_LT(xMax, 2.08) << counter;  // ... and it held them
        ASSERT_GT(xMin, -0.08) << counter;
        EXPECT_TRUE(bitEqual(streams[0]->positions(), streams[1]->positions())) << counter;
        EXPECT_TRUE(bitEqual(streams[0]->velocities(), streams[1]->velocities())) << counter;
    }
}

// A build queries the walls again only for the particles that have moved far since their list
// was made (SimulationImpl.hpp, wallAt): a slow sphere drifting onto a wall while a fast one
// far away forces a build every few steps keeps its list for many builds, and that list must
// still hold the wall when the sphere reaches it. The same bits as with lists made afresh at
// almost every step (tiny skin); a list queried with too short a reach lets the sphere into the
// wall and fails this.
TEST(Simulation, AKeptWallListStillHoldsTheWallItDriftsOnto) {
    std::vector<std::unique_ptr<Simulation>> runs;
    for (double skin : {1e-4, 0.03}) {
        auto c = weightlessWithWallLaw(skin);
        WallMesh wall;  // x = 1, a square of two triangles
        for (double z : {-1.0, 1.0})
            for (double y : {-1.0, 1.0}) wall.vertices.emplace_back(1.0, y, z);
        wall.triangles = {{0, 1, 3}, {0, 3, 2}};
        wall.surfaceIds = {0, 0};
        c->setWallMesh(wall);
        c->setSurfaceMaterial(0, 1);
        // Twelve slow spheres 0.12 m apart across the wall, their starts staggered by 1/12 of
        // the distance between two of their queries (half the skin), so that whatever the reach
        // lacks, one of them meets the wall before the query that would find it.
        for (int k = 0; k < 12; ++k) {
            const auto slow = c->addParticle(Vec3(0.85 + 0.00125 * k, -0.8 + 0.12 * k, 0.05), 0.05, 2600.0);
            c->velocities()[slow] = Vec3(0.1, 0.0, 0.01);
        }
        const auto fast = c->addParticle(Vec3(-5.0, 0.0, 0.0), 0.05, 2600.0);
        c->velocities()[fast] = Vec3(-10.0, 0.0, 0.0);
        c->run(3000);
        runs.push_back(std::move(c));
    }
    // The wide skin's lists were built every few steps, and every slow sphere bounced off the wall.
    EXPECT_GT(runs[1]->neighbourRebuilds(), 500);
    for (int k = 0; k < 12; ++k) {
        EXPECT_LT(runs[1]->velocities()[k].x(), 0.0) << k;
        EXPECT_LT(runs[1]->positions()[k].x(), 0.95) << k;
    }
    EXPECT_TRUE(bitEqual(runs[0]->positions(), runs[1]->positions()));
    EXPECT_TRUE(bitEqual(runs[0]->velocities(), runs[1]->velocities()));
}

// The engine's spatial sort of its internal order changes which sums come first, nothing else:
// a run that sorts every 37 steps (or every step) follows one that never sorts to rounding
// (the gap after 200 steps: 2e-14 m, 2e-11 rad/s). The public arrays keep the caller's indices
// (a mix-up of two particles is a gap of a particle's size), and the contact histories follow
// their pairs into the new order: a shear force not negated when the sort swaps a pair's two
// particles gave a gap of 2e-3 m and 45 rad/s.
TEST(Simulation, ReorderingChangesOnlyRounding) {
    std::vector<std::unique_ptr<Simulation>> runs;
    for (std::int64_t interval : {0, 37, 1}) {
        auto s = makeAvalanche(2);
        s->settings().reorderInterval = interval;
        s->run(200);
        runs.push_back(std::move(s));
    }
    ASSERT_GT(runs[0]->coordinationNumber(), 0.25);
    ASSERT_GT(runs[0]->wallContactCount(), 100u);
    for (std::size_t k = 1; k < runs.size(); ++k) {
        double gap = 0.0, spin = 0.0;
        for (std::size_t i = 0; i < runs[0]->size(); ++i) {
            gap = std::max(gap, (runs[0]->positions()[i] - runs[k]->positions()[i]).norm());
            spin = std::max(spin, (runs[0]->angularVelocities()[i] - runs[k]->angularVelocities()[i]).norm());
        }
        EXPECT_FALSE(bitEqual(runs[0]->positions(), runs[k]->positions())) << k;  // the order did change
        EXPECT_LT(gap, 1e-10) << k;
        EXPECT_LT(spin, 1e-7) << k;
        EXPECT_NEAR(runs[0]->energy().dissipatedFriction, runs[k]->energy().dissipatedFriction,
                    1e-9 * runs[0]->energy().dissipatedFriction) << k;
    }
}

// The same with a module: bonds read the caller's arrays and add to its forces, which the
// engine copies out of and back into its sorted order around the modules every step.
TEST(Simulation, ReorderingChangesOnlyRoundingWithBonds) {
    std::vector<std::unique_ptr<Simulation>> runs;
    std::vector<std::size_t> broken;
    for (std::int64_t interval : {0, 37}) {
        auto s = makeAvalanche(2);
        s->settings().reorderInterval = interval;
        ParallelBondParams bp;
        bp.normalStiffness = bp.shearStiffness = 1e8;  // N/m^3: about 1.5e4 N/m per bond here
        bp.tensileStrength = bp.shearStrength = 2e4;    // Pa: some break on impact
        auto mod = std::make_unique<ParallelBondModule>(bp);
        for (const auto& [i, j] : s->neighbourPairs(0.002)) mod->addBond(*s, i, j);
        auto& bonds = static_cast<ParallelBondModule&>(s->addModule(std::move(mod)));
        ASSERT_GT(bonds.bonds().size(), 1000u);
        s->run(200);
        broken.push_back(bonds.bonds().brokenCount());
        runs.push_back(std::move(s));
    }
    EXPECT_GT(broken[0], 0u);
    EXPECT_EQ(broken[0], broken[1]);
    double gap = 0.0;
    for (std::size_t i = 0; i < runs[0]->size(); ++i)
        gap = std::max(gap, (runs[0]->positions()[i] - runs[1]->positions()[i]).norm());
    EXPECT_FALSE(bitEqual(runs[0]->positions(), runs[1]->positions()));
    EXPECT_LT(gap, 1e-10);
}

// The timestep follows the bonds: with timestepUpdateInterval the engine derives it again
// every so many steps from the bonds intact then, so a mass whose bonds break steps as an
// unbonded one does, and the run is still the same bits for any thread count and across a
// checkpoint taken between two updates.
namespace {
std::unique_ptr<Simulation> makeBondedAvalanche(int threads, std::int64_t dtInterval) {
    auto s = makeAvalanche(threads);
    s->settings().timestepUpdateInterval = dtInterval;
    ParallelBondParams bp;
    bp.normalStiffness = bp.shearStiffness = 1e10;  // N/m^3: stiffer than the contacts, sets dt
    bp.tensileStrength = bp.shearStrength = 3e3;    // Pa: all break on impact
    auto mod = std::make_unique<ParallelBondModule>(bp);
    for (const auto& [i, j] : s->neighbourPairs(0.002)) mod->addBond(*s, i, j);
    s->addModule(std::move(mod));
    return s;
}
const ParallelBonds& bondsOf(Simulation& s) { return static_cast<ParallelBondModule&>(s.module(0)).bonds(); }
}  // namespace

TEST(Simulation, TimestepFollowsTheIntactBondsForAnyThreadCountAndAcrossResume) {
    const auto dir = std::filesystem::temp_directory_path() / "rockslide_dem_dt_update_test";
    std::filesystem::create_directories(dir);
    auto fixed = makeBondedAvalanche(1, 0);
    auto ref = makeBondedAvalanche(2, 50);
    const double dt0 = ref->timestep();
    ASSERT_EQ(fixed->timestep(), dt0);
    ASSERT_GT(bondsOf(*ref).size(), 1000u);
    fixed->run(60);
    EXPECT_EQ(fixed->timestep(), dt0);  // without updates the set-up's timestep throughout
    ref->run(250);
    // Most bonds broke on impact, and the timestep is the critical one of what is left (the
    // last update was after step 250, this state).
    EXPECT_GT(bondsOf(*ref).brokenCount(), bondsOf(*ref).size() / 2);
    EXPECT_EQ(ref->timestep(), ref->settings().timestepSafety * ref->criticalTimestep());
    EXPECT_GT(ref->timestep(), 1.5 * dt0);
    // The same bits on one thread, and resumed (on another thread count) from a checkpoint
    // taken before the first update (at step 50).
    auto one = makeBondedAvalanche(1, 50);
    one->run(250);
    EXPECT_TRUE(bitEqual(one->positions(), ref->positions()));
    EXPECT_TRUE(bitEqual(one->angularVelocities(), ref->angularVelocities()));
    EXPECT_EQ(one->time(), ref->time());
    auto first = makeBondedAvalanche(2, 50);
    first->run(30);
    first->saveCheckpoint(dir / "state.ckpt");
    auto resumed = makeBondedAvalanche(1, 50);
    resumed->loadCheckpoint(dir / "state.ckpt");
    EXPECT_EQ(resumed->timestep(), first->timestep());
    resumed->run(220);
    EXPECT_EQ(resumed->time(), ref->time());
    EXPECT_TRUE(bitEqual(resumed->positions(), ref->positions()));
    EXPECT_TRUE(bitEqual(resumed->velocities(), ref->velocities()));
    EXPECT_EQ(bondsOf(*resumed).breaks().size(), bondsOf(*ref).breaks().size());
    // runUntil ends within one step past its target though the step lengthens on the way
    // (fixed's timestep, dt0, is less than half of this one).
    auto until = makeBondedAvalanche(1, 50);
    const double target = ref->time() - 0.5 * ref->timestep();
    until->runUntil(target);
    EXPECT_GE(until->time(), target);
    EXPECT_LT(until->time() - target, until->timestep());
    EXPECT_EQ(until->step(), ref->step());
    std::filesystem::remove_all(dir);
}

TEST(Simulation, NewtonsThirdLawIsExact) {
    auto a = makeAvalanche(2);
    a->settings().gravity = Vec3::Zero();
    a->run(0);
    // Without walls and gravity the pair forces sum to zero bit for bit: drop the walls by
    // checking a wall-free copy.
    Simulation free(a->settings());
    free.setContactLaw(0, 0, *a->contactLaw(0, 0));
    for (std::size_t i = 0; i < a->size(); ++i) {
        free.addParticle(Vec3(i % 20, (i / 20) % 20, i / 400) * 0.035, 0.018, 2600.0);
        free.velocities()[i] = Vec3(std::sin(i), std::cos(3.0 * i), std::sin(7.0 * i)) * 0.5;
    }
    free.run(0);
    ASSERT_GT(free.coordinationNumber(), 0.5);
    free.run(200);
    Vec3 momentum = Vec3::Zero();
    for (std::size_t i = 0; i < free.size(); ++i) momentum += free.masses()[i] * free.velocities()[i];
    Vec3 initial = Vec3::Zero();
    double scale = 0.0;  // sum of |m v|: the size of the rounding of the momentum sum
    for (std::size_t i = 0; i < free.size(); ++i) {
        initial += free.masses()[i] * Vec3(std::sin(i), std::cos(3.0 * i), std::sin(7.0 * i)) * 0.5;
        scale += free.masses()[i] * free.velocities()[i].norm();
    }
    EXPECT_LT((momentum - initial).norm(), 1e-13 * scale);
}

TEST(Simulation, CheckpointResumeIsBitIdentical) {
    const auto dir = std::filesystem::temp_directory_path() / "rockslide_dem_ckpt_test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "state.ckpt";
    auto ref = makeAvalanche(2);
    ref->run(600);
    auto first = makeAvalanche(2);
    first->run(250);
    first->saveCheckpoint(file);
    EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
    auto resumed = makeAvalanche(1);  // a fresh simulation, other thread count
    resumed->loadCheckpoint(file);
    EXPECT_EQ(resumed->step(), 250);
    resumed->run(350);
    EXPECT_EQ(resumed->step(), ref->step());
    EXPECT_EQ(resumed->time(), ref->time());
    EXPECT_TRUE(bitEqual(resumed->positions(), ref->positions()));
    EXPECT_TRUE(bitEqual(resumed->velocities(), ref->velocities()));
    EXPECT_TRUE(bitEqual(resumed->angularVelocities(), ref->angularVelocities()));
    EXPECT_EQ(resumed->energy().total(), ref->energy().total());
    EXPECT_EQ(resumed->neighbourRebuilds(), ref->neighbourRebuilds());
    // A corrupt file is refused, naming the file.
    {
        std::string bytes;
        {
            std::ifstream in(file, std::ios::binary);
            bytes.assign(std::istreambuf_iterator<char>(in), {});
        }
        bytes[bytes.size() / 2] ^= 0x5a;
        std::ofstream(dir / "bad.ckpt", std::ios::binary) << bytes;
        auto other = makeAvalanche(1);
        EXPECT_THROW(other->loadCheckpoint(dir / "bad.ckpt"), FileError);
    }
    std::filesystem::remove_all(dir);
}

TEST(Simulation, CheckpointKeepsTheTimestepInUseAndRefusesOtherFormats) {
    const auto dir = std::filesystem::temp_directory_path() / "rockslide_dem_ckpt_dt_test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "state.ckpt";
    auto first = makeAvalanche(1);
    first->settings().timestepSafety = 0.15;
    first->run(20);
    const double dtRun = first->timestep();
    first->saveCheckpoint(file);
    auto resumed = makeAvalanche(1);  // safety 0.2: it would pick a larger step of its own
    ASSERT_GT(resumed->timestep(), dtRun * 1.2);
    resumed->loadCheckpoint(file);
    EXPECT_EQ(resumed->timestep(), dtRun);
    const double t0 = resumed->time();
    resumed->run(10);
    EXPECT_DOUBLE_EQ(resumed->time() - t0, 10 * dtRun);
    // A checkpoint of another format version is refused, saying what to do.
    std::string bytes;
    {
        std::ifstream in(file, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    bytes[7] = '1';
    std::ofstream(dir / "v1.ckpt", std::ios::binary) << bytes;
    try {
        makeAvalanche(1)->loadCheckpoint(dir / "v1.ckpt");
        ADD_FAILURE() << "a version-1 checkpoint was accepted";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("another version"), std::string::npos) << e.what();
    }
    std::filesystem::remove_all(dir);
}

TEST(Simulation, CriticalTimestepPerParticleWithModuleStiffness) {
    // A small sphere with one bond, two large ones with one and two bonds: the per-particle
    // estimate is min_i sqrt(m_i / (k_max + k_i)); the global one pairs the smallest mass with
    // the largest stiffness and is smaller here.
    for (bool perParticle : {true, false}) {
        SimulationSettings st;
        st.perParticleTimestep = perParticle;
        Simulation sim(st);
        const double kn = 1e9;
        sim.setContactLaw(0, 0, ContactLaw::linear(kn, kn, 0.3));
        EXPECT_TRUE(std::isinf(sim.criticalTimestep()));  // no particles
        sim.addParticle(Vec3(0, 0, 0), 1.0, 2600.0);
        sim.addParticle(Vec3(3, 0, 0), 2.0, 2600.0);
        sim.addParticle(Vec3(7, 0, 0), 2.0, 2600.0);
        const double mMin = sim.masses()[0];
        EXPECT_DOUBLE_EQ(sim.criticalTimestep(), std::sqrt(mMin / kn));  // no module
        auto mod = std::make_unique<ParallelBondModule>();
        mod->addBond(sim, 0, 1);
        mod->addBond(sim, 1, 2);
        std::vector<double> k(3, 0.0);
        mod->addParticleStiffness(sim, k);
        ASSERT_GT(k[1], k[0]);  // the middle sphere carries two bonds, one of them large
        sim.addModule(std::move(mod));
        double expected = std::numeric_limits<double>::infinity();
        if (perParticle) {
            for (int i = 0; i < 3; ++i) expected = std::min(expected, std::sqrt(sim.masses()[i] / (kn + k[i])));
        } else {
            expected = std::sqrt(mMin / (kn + *std::max_element(k.begin(), k.end())));
        }
        EXPECT_DOUBLE_EQ(sim.criticalTimestep(), expected) << "perParticle=" << perParticle;
        if (perParticle) EXPECT_GT(sim.criticalTimestep(), std::sqrt(mMin / (kn + k[1])));
    }
}

TEST(Simulation, GuardRailsNameStepAndParticle) {
    {  // runaway speed
        SimulationSettings s;
        s.maxSpeed = 5.0;
        s.guardInterval = 1;
        Simulation sim(s);
        sim.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5));
        sim.addParticle(Vec3(0, 0, 0), 0.01, 2500);
        sim.addParticle(Vec3(1, 0, 0), 0.01, 2500);
        try {
            sim.run(100000);
            FAIL() << "no error";
        } catch (const SimulationError& e) {
            EXPECT_GE(e.particle(), 0);
            EXPECT_GT(e.step(), 0);
            EXPECT_NE(std::string(e.what()).find("runaway speed"), std::string::npos);
        }
    }
    {  // lost particle
        SimulationSettings s;
        s.domainMin = Vec3(-1, -1, -1);
        s.domainMax = Vec3(1, 1, 1);
        s.guardInterval = 1;
        Simulation sim(s);
        sim.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5));
        sim.addParticle(Vec3(0, 0, 0), 0.01, 2500);
        sim.addParticle(Vec3(0.5, 0, 0), 0.01, 2500);
        try {
            sim.run(100000);
            FAIL() << "no error";
        } catch (const SimulationError& e) {
            EXPECT_EQ(e.particle(), 0);  // both fall; the lower index is reported first
            EXPECT_NE(std::string(e.what()).find("lost"), std::string::npos);
        }
        // Freeze policy: counted, not an error.
        Simulation sim2(s);
        sim2.settings().lostPolicy = LostPolicy::Freeze;
        sim2.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5));
        sim2.addParticle(Vec3(0, 0, 0), 0.01, 2500);
        sim2.run(10000);
        EXPECT_EQ(sim2.lostCount(), 1u);
        EXPECT_TRUE(sim2.isLost(0));
    }
    {  // NaN
        Simulation sim;
        sim.settings().guardInterval = 1;
        sim.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5));
        sim.addParticle(Vec3(0, 0, 0), 0.01, 2500);
        sim.velocities()[0] = Vec3(std::nan(""), 0, 0);
        EXPECT_THROW(sim.run(10), SimulationError);
    }
    {  // timestep above the critical one
        SimulationSettings s;
        s.timestep = 1.0;
        Simulation sim(s);
        sim.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5));
        sim.addParticle(Vec3(0, 0, 0), 0.01, 2500);
        try {
            sim.run(1);
            FAIL() << "no error";
        } catch (const SimulationError& e) {
            EXPECT_NE(std::string(e.what()).find("critical"), std::string::npos);
        }
    }
    {  // missing law
        Simulation sim;
        sim.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5));
        sim.addParticle(Vec3(0, 0, 0), 0.01, 2500, 0);
        sim.addParticle(Vec3(1, 0, 0), 0.01, 2500, 1);
        EXPECT_THROW(sim.run(1), SimulationError);
        EXPECT_THROW(sim.setContactLaw(0, 1, ContactLaw::linear(-1, 1, 0.5)), ParameterError);
    }
}

TEST(Simulation, FixedParticlesHoldAndNeighbourPairs) {
    Simulation sim;
    sim.setContactLaw(0, 0, ContactLaw::linear(1e5, 1e5, 0.5, 0.5));
    sim.addParticle(Vec3(0, 0, 0), 0.01, 2500, 0, 7);
    sim.addParticle(Vec3(0.0205, 0, 0), 0.01, 2500, 0, 7);
    sim.addParticle(Vec3(0.05, 0, 0), 0.01, 2500, 0, 8);
    const auto pairs = sim.neighbourPairs(0.001);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0], std::make_pair(0, 1));
    EXPECT_EQ(sim.neighbourPairs(0.01).size(), 2u);
    sim.setGroupFixed(7, true);
    sim.run(1000);
    EXPECT_EQ(sim.positions()[0], Vec3(0, 0, 0));
    EXPECT_EQ(sim.positions()[1], Vec3(0.0205, 0, 0));
    EXPECT_LT(sim.positions()[2].z(), -0.01);  // group 8 falls
    sim.setGroupFixed(7, false);
    sim.run(100);
    EXPECT_LT(sim.positions()[0].z(), 0.0);
}
