// Child processes: exit codes come back in list order, a signal as 128 + its number, each child's
// output lands in its own log, no more than `jobs` run at once (each child appends to a shared
// file on start and end; the running count read from it never exceeds the limit), and a command
// that cannot start is an error.
#include <gtest/gtest.h>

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
