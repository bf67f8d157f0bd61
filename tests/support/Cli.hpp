#pragma once
// The CLI under test as a user runs it: `CI=true [LAUNCHER] rockslide ARGS`, stderr folded into stdout;
// its exit code (-1 if it did not exit normally) and everything it printed.
#include <sys/wait.h>

#include <cstdio>
#include <string>

#include "tests/support/TestPaths.hpp"

namespace rockslide::testing {

struct CliResult {
    int code;
    std::string output;
};

// `launcher` goes before the CLI: "mpirun -np 2" runs it as the ranks of an MPI job.
inline CliResult runCli(const std::string& args, const std::string& launcher = "") {
    const std::string cmd = std::string("CI=true ") + launcher + (launcher.empty() ? "" : " ") + ROCKSLIDE_CLI + " " +
                            args + " 2>&1";
    CliResult r{-1, ""};
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof buf, p)) r.output.append(buf, n);
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace rockslide::testing
