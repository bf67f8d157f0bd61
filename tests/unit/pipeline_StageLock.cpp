// The stage lock (pipeline/StageLock.hpp) with real processes: two forked runs of one config
// compute a shared stage once; a stale lock (a dead PID on this host, an expired lease of
// another host) is taken over; a live holder that renews its lease keeps its lock past the lease.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/ProcessTag.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "pipeline/StageContext.hpp"
#include "pipeline/StageLock.hpp"
#include "tests/support/Scratch.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

fs::path g_computations;  // each computation of the slow stage appends its PID here

// Takes long enough (1 s) that two runs started together are both inside it at once.
class SlowStage : public Stage {
public:
    std::string name() const override { return "faux.slow"; }
    std::string summary() const override { return "slow"; }
    void declareOptions(OptionSet& o) const override { o.add("value", OptionType::Integer, "a value").defaultValue(1); }
    std::vector<std::string> inputs(const Options&) const override { return {}; }
    void run(StageContext& ctx) const override {
        std::ofstream(g_computations, std::ios::app) << ::getpid() << "\n";
        std::this_thread::sleep_for(std::chrono::seconds(1));
        writeFileAtomic(ctx.output("value.txt"), std::to_string(ctx.options().integer("value")));
    }
};

int countLines(const fs::path& file) {
    std::ifstream in(file);
    int n = 0;
    std::string line;
    while (std::getline(in, line)) n += !line.empty();
    return n;
}

double nowUnix() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A PID that existed and is gone.
pid_t deadPid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
}

class StageLockTest : public ::testing::Test {
protected:
    void SetUp() override {
        m_dir = rockslide::testing::freshScratchDir(std::string("stagelock_") +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
        g_computations = m_dir / "computations.txt";
        m_registry.add(std::make_unique<SlowStage>());
        m_config = m_dir / "slow.yaml";
        std::ofstream(m_config) << "output_dir: " << (m_dir / "out").string() << "\nrun: r\nstages: [faux.slow]\n";
    }
    RunReport run(const std::string& runName) {
        RunRequest r;
        r.configFile = m_config;
        r.overrides = {"run=" + runName};
        return Runner(m_registry).run(r);
    }
    fs::path lockFileOfTheStage() {
        // The key does not depend on the run name: ask a validate-only run for it.
        RunRequest r;
        r.configFile = m_config;
        r.validateOnly = true;
        const RunReport report = Runner(m_registry).run(r);
        fs::create_directories(m_dir / "out" / ".stages");
        return report.stages.at(0).dir.string() + ".lock";
    }
    fs::path m_dir, m_config;
    Registry m_registry;
};

TEST_F(StageLockTest, TwoProcessesNeedingOneKeyComputeItOnce) {
    int gate[2];
    ASSERT_EQ(::pipe(gate), 0);
    pid_t children[2];
    for (int k = 0; k < 2; ++k) {
        children[k] = ::fork();
        ASSERT_GE(children[k], 0);
        if (children[k] == 0) {
            ::close(gate[1]);
            char c;
            while (::read(gate[0], &c, 1) > 0) {
            }  // both start when the parent closes the gate
            try {
                run("r" + std::to_string(k));
            } catch (const std::exception& e) {
                std::fprintf(stderr, "child %d: %s\n", k, e.what());
                ::_exit(1);
            }
            ::_exit(0);
        }
    }
    ::close(gate[0]);
    ::close(gate[1]);
    for (pid_t c : children) {
        int status = 0;
        ASSERT_EQ(::waitpid(c, &status, 0), c);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    EXPECT_EQ(countLines(g_computations), 1);  // computed once
    int ran = 0, linked = 0;
    for (const char* r : {"r0", "r1"}) {
        EXPECT_EQ(readFile(m_dir / "out" / r / "faux.slow" / "value.txt"), "1") << r;
        const auto log = nlohmann::json::parse(readFile(m_dir / "out" / r / "run.json"));
        const std::string status = log["stages"][0]["status"];
        ran += status == "ran";
        linked += status == "up to date" && log["stages"][0].value("made_by", "") == "another process";
    }
    EXPECT_EQ(ran, 1);
    EXPECT_EQ(linked, 1);
    // Only the keyed folder is left: no .lock, no .lock.tmp-, no .tmp- of the losing process.
    std::string left;
    for (const auto& e : fs::directory_iterator(m_dir / "out" / ".stages")) left += e.path().filename().string() + " ";
    const RunReport again = run("r2");
    EXPECT_EQ(again.stages.at(0).status, StageOutcome::Status::UpToDate);
    EXPECT_EQ(left, again.stages.at(0).dir.filename().string() + " ");
}

TEST_F(StageLockTest, ALockOfADeadProcessOnThisHostIsTakenOver) {
    const fs::path lock = lockFileOfTheStage();
    // A lease far in the future: only the dead PID says it is stale.
    const nlohmann::json stale = {{"host", hostName()},
                                  {"pid", static_cast<long>(deadPid())},
                                  {"token", "killed"},
                                  {"lease_expires_unix", nowUnix() + 3600}};
    std::ofstream(lock) << stale.dump();
    ASSERT_NE(StageLock::staleReason(stale, nowUnix()), "");
    const RunReport r = run("r");
    EXPECT_EQ(r.stages.at(0).status, StageOutcome::Status::Ran);
    EXPECT_EQ(countLines(g_computations), 1);
    EXPECT_FALSE(fs::exists(lock));
}

TEST_F(StageLockTest, AnExpiredLeaseOfAnotherHostIsTakenOver) {
    const fs::path lock = lockFileOfTheStage();
    const nlohmann::json stale = {{"host", "elsewhere.invalid"},
                                  {"pid", 1},
                                  {"token", "dead-host"},
                                  {"lease_expires_unix", nowUnix() - 5}};
    std::ofstream(lock) << stale.dump();
    const RunReport r = run("r");
    EXPECT_EQ(r.stages.at(0).status, StageOutcome::Status::Ran);
    EXPECT_EQ(countLines(g_computations), 1);
    EXPECT_FALSE(fs::exists(lock));
    // A live lease of another host is not stale: it may be computing on a machine we cannot see.
    nlohmann::json live = stale;
    live["lease_expires_unix"] = nowUnix() + 60;
    EXPECT_EQ(StageLock::staleReason(live, nowUnix()), "");
}

TEST_F(StageLockTest, AHolderThatRenewsKeepsItsLockPastTheLease) {
    const fs::path lock = m_dir / "thing.lock";
    StageLockOptions fast;
    fast.leaseSeconds = 0.4;  // renewed every 0.1 s
    fast.pollSeconds = 0.05;
    fast.settleSeconds = 0.1;
    const fs::path holding = m_dir / "holding", released = m_dir / "released";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        {
            auto held = StageLock::acquire(lock, [] { return false; }, fast);
            std::ofstream(holding) << "1";
            std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // several leases
            std::ofstream(released) << "1";
        }
        ::_exit(0);
    }
    while (!fs::exists(holding)) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    bool tookOver = false;
    auto mine = StageLock::acquire(
        lock, [] { return false; }, fast, {}, [&](const nlohmann::json&, const std::string&) { tookOver = true; });
    ASSERT_NE(mine, nullptr);
    // We got the lock only once the holder let it go, not by taking over a live holder's lease.
    EXPECT_TRUE(fs::exists(released));
    EXPECT_FALSE(tookOver);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST_F(StageLockTest, AWaiterReturnsWithoutTheLockOnceTheOutputIsComplete) {
    const fs::path lock = m_dir / "other.lock";
    const nlohmann::json live = {{"host", "elsewhere.invalid"}, {"pid", 1}, {"token", "t"},
                                 {"lease_expires_unix", nowUnix() + 60}};
    std::ofstream(lock) << live.dump();
    int polls = 0;
    StageLockOptions fast;
    fast.pollSeconds = 0.01;
    const auto got = StageLock::acquire(lock, [&] { return ++polls > 3; }, fast);
    EXPECT_EQ(got, nullptr);
    EXPECT_TRUE(fs::exists(lock));  // another holder's lock is not ours to remove
}

}  // namespace
