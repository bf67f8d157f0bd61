// A run killed with SIGKILL at an arbitrary moment restarts from its last checkpoint and ends
// bit-identical to an uninterrupted run. (Own test binary: the child is forked before this
// process has started any OpenMP thread.)
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "dem/Simulation.hpp"

using namespace rockslide::dem;

namespace {
std::unique_ptr<Simulation> makeBox(int threads) {
    SimulationSettings s;
    s.threads = threads;
    auto sim = std::make_unique<Simulation>(s);
    sim->setContactLaw(0, 0, ContactLaw::linear(1e5, 5e4, 0.4, 0.5));
    sim->setContactLaw(0, 1, ContactLaw::linear(1e5, 5e4, 0.3, 0.5));
    sim->addPlane(Vec3(0, 0, 0), Vec3(0, 0, 1), 1);
    sim->addPlane(Vec3(0, 0, 0), Vec3(1, 0, 0), 1);
    sim->addPlane(Vec3(0, 0, 0), Vec3(0, 1, 0), 1);
    sim->addPlane(Vec3(1, 0, 0), Vec3(-1, 0, 0), 1);
    sim->addPlane(Vec3(0, 1, 0), Vec3(0, -1, 0), 1);
    for (int k = 0; k < 2500; ++k)
        sim->addParticle(Vec3(0.05 + 0.9 * ((k * 37) % 100) / 100.0, 0.05 + 0.9 * ((k * 11) % 50) / 50.0,
                              0.03 + 0.04 * k / 50.0),
                         0.011 + 0.004 * ((k * 7) % 10) / 10.0, 2600.0);
    return sim;
}
}  // namespace

TEST(CheckpointKill, ResumeAfterSigkillIsBitIdentical) {
    const auto dir = std::filesystem::temp_directory_path() / ("rockslide_kill_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const auto ckpt = dir / "run.ckpt";
    const std::int64_t total = 3000, every = 200;
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        auto sim = makeBox(2);
        sim->run(total * 100, [&](Simulation& s) {
            s.saveCheckpoint(ckpt);
            return true;
        }, every);
        _exit(0);
    }
    // Kill it at an arbitrary moment after a couple of checkpoints.
    for (int k = 0; k < 600 && !std::filesystem::exists(ckpt); ++k)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    ASSERT_TRUE(std::filesystem::exists(ckpt));

    auto resumed = makeBox(1);
    resumed->loadCheckpoint(ckpt);
    const std::int64_t at = resumed->step();
    std::printf("killed; resuming from step %lld\n", static_cast<long long>(at));
    ASSERT_GT(at, 0);
    ASSERT_EQ(at % every, 0);
    if (at < total) resumed->run(total - at);

    auto ref = makeBox(2);
    ref->run(std::max(total, at));
    ASSERT_EQ(ref->step(), resumed->step());
    EXPECT_EQ(0, std::memcmp(ref->positions().data(), resumed->positions().data(), ref->size() * sizeof(Vec3)));
    EXPECT_EQ(0, std::memcmp(ref->velocities().data(), resumed->velocities().data(), ref->size() * sizeof(Vec3)));
    std::filesystem::remove_all(dir);
}
