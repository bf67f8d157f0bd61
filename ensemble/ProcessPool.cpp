// fork/exec, one log file per child, waitpid for whichever ends first.
#include "ensemble/ProcessPool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <string_view>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"

extern char** environ;

namespace rockslide {

namespace {
using Clock = std::chrono::steady_clock;

// fork and exec, not posix_spawn: the child asks the kernel to send it SIGTERM when its parent
// dies (PR_SET_PDEATHSIG), so that a sweep or an MPI rank that is killed (mpirun ends every
// rank when one dies) leaves no run computing on. A killed run's stage lock and temporary folder
// are taken over and removed by the next run on the same output folder (pipeline/StageLock.hpp).
// An exec that fails reports its errno through a close-on-exec pipe, so a command that cannot
// start is an error here, as posix_spawn's would be.
pid_t spawn(const ProcessJob& job, const std::vector<std::string>& extraEnvironment) {
    if (job.argv.empty()) throw Error("runProcesses: a job without a command");
    std::filesystem::create_directories(job.log.parent_path());
    std::vector<char*> args;
    for (const auto& a : job.argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    // The child's environment is ours without the variables by which an MPI launcher (Open MPI,
    // PMI, PMIx) tells a process that it is a rank: a child run is a plain process, even when
    // this one is a rank of an mpirun job (ensemble/MpiSlots.hpp).
    std::vector<char*> env;
    for (char** e = environ; *e; ++e) {
        const std::string_view v(*e);
        if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0) continue;
        env.push_back(*e);
    }
    for (const auto& e : extraEnvironment) env.push_back(const_cast<char*>(e.c_str()));
    env.push_back(nullptr);
    const std::string log = job.log.string();
    int errPipe[2];
    if (pipe2(errPipe, O_CLOEXEC) != 0) throw Error(std::string("runProcesses: pipe: ") + std::strerror(errno));
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) {
        const int e = errno;
        close(errPipe[0]);
        close(errPipe[1]);
        throw Error(fmt::format("cannot start {}: {}", job.argv[0], std::strerror(e)));
    }
    if (pid == 0) {
        // The child: async-signal-safe calls only until exec.
        close(errPipe[0]);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent) _exit(128 + SIGTERM);  // the parent died before the prctl
        int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, STDOUT_FILENO);
            dup2(fd, STDERR_FILENO);
            if (fd > STDERR_FILENO) close(fd);
            close(STDIN_FILENO);
            execve(args[0], args.data(), env.data());
        }
        const int e = errno;
        [[maybe_unused]] const ssize_t n = write(errPipe[1], &e, sizeof e);
        _exit(127);
    }
    close(errPipe[1]);
    int childErrno = 0;
    ssize_t got = 0;
    do {
        got = read(errPipe[0], &childErrno, sizeof childErrno);
    } while (got < 0 && errno == EINTR);
    close(errPipe[0]);
    if (got > 0) {  // exec (or opening the log) failed: the child has exited
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        throw Error(fmt::format("cannot start {}: {}", job.argv[0], std::strerror(childErrno)));
    }
    return pid;
}

double nowSeconds() {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}
}  // namespace

LocalSlots::LocalSlots(int jobs) : m_jobs(jobs) {
    if (jobs < 1) throw Error(fmt::format("runProcesses: jobs must be >= 1 (got {})", jobs));
}

LocalSlots::~LocalSlots() {
    while (!m_running.empty()) {
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0 && errno != EINTR) break;
        m_running.erase(pid);
    }
}

void LocalSlots::start(std::size_t index, const ProcessJob& job) {
    m_running[spawn(job, m_environment)] = {index, nowSeconds()};
}

std::string LocalSlots::describe() const {
    return fmt::format("{} at a time", m_jobs);
}

bool LocalSlots::reap(int pid, int status, std::pair<std::size_t, ProcessOutcome>& ended) {
    const auto it = m_running.find(pid);
    if (it == m_running.end()) return false;  // not one of ours
    ProcessOutcome o;
    o.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    o.seconds = nowSeconds() - it->second.second;
    ended = {it->second.first, o};
    m_running.erase(it);
    return true;
}

std::pair<std::size_t, ProcessOutcome> LocalSlots::waitAny() {
    if (m_running.empty()) throw Error("runProcesses: waiting with no child running");
    std::pair<std::size_t, ProcessOutcome> ended;
    for (;;) {
        int status = 0;
        pid_t pid = 0;
        do {
            pid = waitpid(-1, &status, 0);
        } while (pid < 0 && errno == EINTR);
        if (pid < 0) throw Error(std::string("runProcesses: waitpid: ") + std::strerror(errno));
        if (reap(pid, status, ended)) return ended;
    }
}

bool LocalSlots::poll(std::pair<std::size_t, ProcessOutcome>& ended) {
    for (const auto& [pid, what] : m_running) {
        int status = 0;
        pid_t got = 0;
        do {
            got = waitpid(pid, &status, WNOHANG);
        } while (got < 0 && errno == EINTR);
        if (got < 0) throw Error(std::string("runProcesses: waitpid: ") + std::strerror(errno));
        if (got == pid) return reap(pid, status, ended);
    }
    return false;
}

std::vector<ProcessOutcome> runProcesses(const std::vector<ProcessJob>& list, ProcessSlots& slots,
                                         const std::function<void(std::size_t, const ProcessOutcome&)>& onDone) {
    if (slots.running() != 0) throw Error("runProcesses: the slots are still running another list's children");
    std::vector<ProcessOutcome> out(list.size());
    std::size_t next = 0;
    try {
        while (next < list.size() || slots.running() > 0) {
            while (next < list.size() && static_cast<int>(slots.running()) < slots.capacity()) {
                slots.start(next, list[next]);
                ++next;
            }
            if (slots.running() > 0) {
                const auto [index, outcome] = slots.waitAny();
                out[index] = outcome;
                if (onDone) onDone(index, outcome);
            }
        }
    } catch (...) {
        // Leave no orphan behind: wait for the children already started.
        while (slots.running() > 0) {
            try {
                slots.waitAny();
            } catch (...) {
                break;
            }
        }
        throw;
    }
    return out;
}

std::vector<ProcessOutcome> runProcesses(const std::vector<ProcessJob>& list, int jobs,
                                         const std::function<void(std::size_t, const ProcessOutcome&)>& onDone) {
    LocalSlots slots(jobs);
    return runProcesses(list, slots, onDone);
}

std::filesystem::path selfExecutable() {
    return std::filesystem::read_symlink("/proc/self/exe");
}

ProcessJob pipelineRunJob(const std::filesystem::path& executable, const std::filesystem::path& config, int threads,
                          const std::vector<std::string>& overrides, const std::filesystem::path& log) {
    ProcessJob j;
    j.argv = {executable.string(), "run", config.string()};
    if (threads > 0) j.argv.insert(j.argv.end(), {"--threads", std::to_string(threads)});
    for (const auto& o : overrides) j.argv.insert(j.argv.end(), {"--set", o});
    j.log = log;
    return j;
}

namespace {

// The last line of a child's log that starts with "rockslide:" (its own error message).
std::string lastErrorLine(const std::filesystem::path& log) {
    std::string last = "no error message", text;
    try {
        text = readFile(log);
    } catch (const std::exception&) {
        return last;
    }
    std::size_t pos = 0;
    while (pos < text.size()) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        const std::string line = text.substr(pos, end - pos);
        if (line.rfind("rockslide:", 0) == 0) last = line;
        pos = end + 1;
    }
    return last;
}

}  // namespace

std::string failureText(const ProcessJob& job, const ProcessOutcome& outcome) {
    return fmt::format("{} (exit {}; log {})", lastErrorLine(job.log), outcome.exitCode, job.log.string());
}

}  // namespace rockslide
