#pragma once
// Runs commands as child processes, at most `jobs` at a time: how `rockslide diagnose` and
// `rockslide twin` spread their pipeline runs over the machine's cores (--jobs N = N processes).
// Each child's stdout and stderr go to its own log file; a child is one `rockslide run` with
// its own outputs/<run>/, so children share the keyed stage folders only where the caller has
// made sure the shared stages are complete before launching them (see diagnosis/Diagnosis.hpp).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rockslide {

struct ProcessJob {
    std::vector<std::string> argv;  // argv[0] is the executable's path
    std::filesystem::path log;      // stdout and stderr, created or truncated
};

struct ProcessOutcome {
    int exitCode = -1;  // the child's exit status; 128 + signal when a signal ended it
    double seconds = 0;
};

// Runs every job, at most `jobs` (>= 1) at once, in list order as slots free up, and waits for
// all of them; `onDone(index, outcome)` is called as each finishes (from the calling thread).
// Throws rockslide::Error when a child cannot be started.
std::vector<ProcessOutcome> runProcesses(const std::vector<ProcessJob>& list, int jobs,
                                         const std::function<void(std::size_t, const ProcessOutcome&)>& onDone = {});

// A child `rockslide run CONFIG [--threads T] --set O ...` (threads 0: the config's own) with
// its output in `log`: what sweep, backanalyse and diagnose launch for each pipeline run.
ProcessJob pipelineRunJob(const std::filesystem::path& executable, const std::filesystem::path& config, int threads,
                          const std::vector<std::string>& overrides, const std::filesystem::path& log);

// A failed child run as "<its error line> (exit N; log FILE)": the error line is the last line
// of its log that starts with "rockslide:" ("no error message" when there is none).
std::string failureText(const ProcessJob& job, const ProcessOutcome& outcome);

// The path of the running executable (/proc/self/exe), for re-invoking `rockslide run`.
std::filesystem::path selfExecutable();

}  // namespace rockslide
