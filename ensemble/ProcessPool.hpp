#pragma once
// Runs commands as child processes, at most a number of slots at a time: how `rockslide sweep`,
// `backanalyse` and `diagnose` spread their pipeline runs over a machine's cores (--jobs N = N
// processes) or over the ranks of an mpirun job.
// Each child's stdout and stderr go to its own log file; a child is one `rockslide run` with
// its own outputs/<run>/, and children that need the same keyed stage folder compute it once
// (the stage lock, pipeline/StageLock.hpp).
#include <filesystem>
#include <functional>
#include <map>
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

// Where child processes run: a fixed number of slots, each running one child at a time. The
// scheduler (runProcesses) is the same whatever the slots are: this machine's (LocalSlots, the
// `--jobs N` of sweep, backanalyse and diagnose) or every rank's of an `mpirun` job
// (ensemble/MpiSlots.hpp).
class ProcessSlots {
  public:
    virtual ~ProcessSlots() = default;
    // Children at once, >= 1.
    virtual int capacity() const = 0;
    // Starts `job` as child number `index`; called only while fewer than capacity() run.
    // Throws rockslide::Error when the child cannot be started.
    virtual void start(std::size_t index, const ProcessJob& job) = 0;
    // Blocks until one started child ends; its index and outcome.
    virtual std::pair<std::size_t, ProcessOutcome> waitAny() = 0;
    // Children started and not yet returned by waitAny.
    virtual std::size_t running() const = 0;
    // For the progress line: "2 at a time", "2 ranks x 1 at a time".
    virtual std::string describe() const = 0;
};

// `jobs` (>= 1) children at once on this machine (fork and exec, waitpid); a child gets SIGTERM
// when this process dies.
class LocalSlots : public ProcessSlots {
  public:
    explicit LocalSlots(int jobs);
    ~LocalSlots() override;  // waits for children still running (no orphans)
    int capacity() const override { return m_jobs; }
    void start(std::size_t index, const ProcessJob& job) override;
    std::pair<std::size_t, ProcessOutcome> waitAny() override;
    std::size_t running() const override { return m_running.size(); }
    std::string describe() const override;
    // waitAny without blocking: false when no child has ended yet.
    bool poll(std::pair<std::size_t, ProcessOutcome>& ended);
    // "NAME=VALUE" added to every child's environment from now on.
    void addEnvironment(std::string entry) { m_environment.push_back(std::move(entry)); }

  private:
    bool reap(int pid, int status, std::pair<std::size_t, ProcessOutcome>& ended);
    int m_jobs;
    std::vector<std::string> m_environment;
    std::map<int, std::pair<std::size_t, double>> m_running;  // pid -> (index, start time, s)
};

// Runs every job in `slots`, in list order as slots free up, and waits for all of them;
// `onDone(index, outcome)` is called as each finishes (from the calling thread). When starting
// a child fails, waits for those already started and rethrows.
std::vector<ProcessOutcome> runProcesses(const std::vector<ProcessJob>& list, ProcessSlots& slots,
                                         const std::function<void(std::size_t, const ProcessOutcome&)>& onDone = {});
// The same on `jobs` (>= 1) local slots.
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
