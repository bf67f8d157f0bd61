// fork/exec with posix_spawn, one log file per child, waitpid for whichever ends first.
#include "ensemble/ProcessPool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"

extern char** environ;

namespace rockslide {

namespace {
using Clock = std::chrono::steady_clock;

pid_t spawn(const ProcessJob& job) {
    if (job.argv.empty()) throw Error("runProcesses: a job without a command");
    std::filesystem::create_directories(job.log.parent_path());
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
    std::vector<char*> args;
    for (const auto& a : job.argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw Error(fmt::format("cannot start {}: {}", job.argv[0], std::strerror(rc)));
    return pid;
}
}  // namespace

std::vector<ProcessOutcome> runProcesses(const std::vector<ProcessJob>& list, int jobs,
                                         const std::function<void(std::size_t, const ProcessOutcome&)>& onDone) {
    if (jobs < 1) throw Error(fmt::format("runProcesses: jobs must be >= 1 (got {})", jobs));
    std::vector<ProcessOutcome> out(list.size());
    std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
    std::size_t next = 0;
    auto reapOne = [&] {
        int status = 0;
        pid_t pid = 0;
        do {
            pid = waitpid(-1, &status, 0);
        } while (pid < 0 && errno == EINTR);
        if (pid < 0) throw Error(std::string("runProcesses: waitpid: ") + std::strerror(errno));
        const auto it = running.find(pid);
        if (it == running.end()) return;  // not one of ours
        ProcessOutcome& o = out[it->second.first];
        o.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        o.seconds = std::chrono::duration<double>(Clock::now() - it->second.second).count();
        const std::size_t index = it->second.first;
        running.erase(it);
        if (onDone) onDone(index, o);
    };
    try {
        while (next < list.size() || !running.empty()) {
            while (next < list.size() && static_cast<int>(running.size()) < jobs) {
                running[spawn(list[next])] = {next, Clock::now()};
                ++next;
            }
            if (!running.empty()) reapOne();
        }
    } catch (...) {
        // Leave no orphan behind: wait for the children already started.
        while (!running.empty()) {
            int status = 0;
            const pid_t pid = waitpid(-1, &status, 0);
            if (pid < 0 && errno != EINTR) break;
            running.erase(pid);
        }
        throw;
    }
    return out;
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
