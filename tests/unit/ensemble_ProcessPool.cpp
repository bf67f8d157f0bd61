// Child processes: exit codes come back in list order, a signal as 128 + its number, each child's
// output lands in its own log, no more than `jobs` run at once (each child appends to a shared
// file on start and end; the running count read from it never exceeds the limit), and a command
// that cannot start is an error; a child whose parent is killed ends too.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ensemble/ProcessPool.hpp"
#include "pipeline/Errors.hpp"
#include "tests/support/Scratch.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
    return rockslide::testing::freshScratchDir("pool_" + name);
}
std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}
}  // namespace

TEST(ProcessPool, ExitCodesLogsAndSignals) {
    const fs::path d = scratch("codes");
    std::vector<ProcessJob> jobs = {{{"/bin/sh", "-c", "echo out; echo err 1>&2; exit 3"}, d / "a.log"},
                                    {{"/bin/sh", "-c", "exit 0"}, d / "b.log"},
                                    {{"/bin/sh", "-c", "kill -9 $$"}, d / "c.log"}};
    std::vector<std::size_t> finished;
    const auto out = runProcesses(jobs, 2, [&](std::size_t i, const ProcessOutcome&) { finished.push_back(i); });
    ASSERT_EQ(out.size(), 3u);
    EXPECT_EQ(out[0].exitCode, 3);
    EXPECT_EQ(out[1].exitCode, 0);
    EXPECT_EQ(out[2].exitCode, 128 + 9);
    EXPECT_EQ(finished.size(), 3u);
    EXPECT_EQ(slurp(d / "a.log"), "out\nerr\n");
    fs::remove_all(d);
}

TEST(ProcessPool, NeverRunsMoreThanJobsAtOnce) {
    const fs::path d = scratch("limit");
    const fs::path trace = d / "trace";
    std::vector<ProcessJob> jobs;
    for (int i = 0; i < 6; ++i)
        jobs.push_back({{"/bin/sh", "-c", "echo + >> " + trace.string() + "; sleep 0.2; echo - >> " + trace.string()},
                        d / (std::to_string(i) + ".log")});
    runProcesses(jobs, 2);
    int running = 0, most = 0, starts = 0;
    std::ifstream in(trace);
    for (std::string line; std::getline(in, line);) {
        running += line == "+" ? 1 : -1;
        starts += line == "+";
        most = std::max(most, running);
    }
    EXPECT_EQ(starts, 6);
    EXPECT_EQ(running, 0);
    EXPECT_LE(most, 2);
    EXPECT_GE(most, 2);  // and it did use both slots
    fs::remove_all(d);
}

TEST(ProcessPool, ACommandThatCannotStartIsAnError) {
    const fs::path d = scratch("missing");
    EXPECT_THROW(runProcesses({{{"/nonexistent/rockslide"}, d / "x.log"}}, 1), Error);
    EXPECT_THROW(runProcesses({}, 0), Error);
    fs::remove_all(d);
}

namespace {
// True once `pid` has exited (gone, or a zombie that nobody has reaped yet).
bool exited(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    if (!stat) return true;
    std::string line;
    std::getline(stat, line);
    const std::size_t close = line.rfind(')');
    return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}
}  // namespace

TEST(ProcessPool, AChildEndsWhenItsParentIsKilled) {
    // A parent (a forked copy of this test) runs one child that would sleep for 60 s; the parent
    // is killed with SIGKILL, as mpirun ends a rank, and the child does not compute on: it gets
    // SIGTERM from the kernel (PR_SET_PDEATHSIG).
    const fs::path d = scratch("orphan");
    const fs::path pidFile = d / "child.pid";
    const pid_t parent = fork();
    ASSERT_GE(parent, 0);
    if (parent == 0) {
        const std::string script = "echo $$ > " + pidFile.string() + ".tmp && mv " + pidFile.string() + ".tmp " +
                                   pidFile.string() + " && exec sleep 60";
        runProcesses({{{"/bin/sh", "-c", script}, d / "child.log"}}, 1);
        _exit(0);
    }
    for (int k = 0; k < 1000 && !fs::exists(pidFile); ++k) usleep(10000);
    ASSERT_TRUE(fs::exists(pidFile));
    const pid_t child = static_cast<pid_t>(std::stol(slurp(pidFile)));
    EXPECT_FALSE(exited(child));  // it is running under its parent
    ASSERT_EQ(kill(parent, SIGKILL), 0);
    int status = 0;
    waitpid(parent, &status, 0);
    bool gone = false;
    for (int k = 0; k < 500 && !gone; ++k) {  // up to 5 s; the sleep would last 60
        gone = exited(child);
        if (!gone) usleep(10000);
    }
    EXPECT_TRUE(gone) << "child " << child << " computes on after its parent was killed";
    if (!gone) kill(child, SIGKILL);
    fs::remove_all(d);
}
