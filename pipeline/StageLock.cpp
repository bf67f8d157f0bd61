#include "pipeline/StageLock.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <random>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "pipeline/ProcessTag.hpp"

namespace rockslide {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double nowUnix() {
    return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void sleepFor(double seconds) { std::this_thread::sleep_for(std::chrono::duration<double>(seconds)); }

std::string newToken() {
    std::random_device rd;
    const unsigned long long r = (static_cast<unsigned long long>(rd()) << 32) ^ rd();
    return fmt::format("{}-{:016x}", processTag(), r);
}

// The lock's content, or nullopt when there is no lock; a file that is not a JSON object comes
// back as an empty object (judged by its age, below).
std::optional<json> readLock(const fs::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) return std::nullopt;
        throw IoError(file.string(), std::string("cannot read the stage lock: ") + std::strerror(errno));
    }
    std::string text;
    char buf[1024];
    ssize_t n = 0;
    while ((n = ::read(fd, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
    ::close(fd);
    try {
        json j = json::parse(text);
        if (j.is_object()) return j;
    } catch (const std::exception&) {
    }
    return json::object();
}

// Writes `content` to this process's private temporary name beside the lock.
fs::path writeTemp(const fs::path& lock, const json& content) {
    const fs::path tmp = lock.string() + ".tmp-" + processTag();
    const std::string text = content.dump() + "\n";
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(tmp.string(), std::string("cannot write the stage lock: ") + std::strerror(errno));
    const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    const int err = errno;
    ::close(fd);
    if (!ok) {
        ::unlink(tmp.c_str());
        throw IoError(tmp.string(), std::string("cannot write the stage lock: ") + std::strerror(err));
    }
    return tmp;
}

// Creates the lock with `content` if no lock exists: true when this process now holds it.
bool tryCreate(const fs::path& lock, const json& content) {
    const fs::path tmp = writeTemp(lock, content);
    const int rc = ::link(tmp.c_str(), lock.c_str());
    const int err = errno;
    ::unlink(tmp.c_str());
    if (rc == 0) return true;
    if (err == EEXIST) return false;
    throw IoError(lock.string(), std::string("cannot create the stage lock: ") + std::strerror(err),
                  "the output folder must be writable (on NFS, hard links must be allowed)");
}

// Replaces the lock by `content` in one step.
void replace(const fs::path& lock, const json& content) {
    const fs::path tmp = writeTemp(lock, content);
    if (::rename(tmp.c_str(), lock.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        throw IoError(lock.string(), std::string("cannot renew the stage lock: ") + std::strerror(err));
    }
}

std::string tokenOf(const std::optional<json>& j) {
    return j && j->contains("token") && (*j)["token"].is_string() ? (*j)["token"].get<std::string>() : "";
}

}  // namespace

std::string StageLock::staleReason(const json& c, double now) {
    if (!c.is_object() || !c.contains("lease_expires_unix") || !c["lease_expires_unix"].is_number())
        return "it is unreadable";
    const double expires = c["lease_expires_unix"].get<double>();
    if (now > expires) return fmt::format("its lease expired {:.0f} s ago", now - expires);
    if (c.contains("host") && c["host"].is_string() && c.contains("pid") && c["pid"].is_number_integer()) {
        const std::string tag = c["host"].get<std::string>() + "-" + std::to_string(c["pid"].get<long>());
        if (isDeadLocalProcess(tag)) return fmt::format("its process {} on this host has ended", c["pid"].get<long>());
    }
    return "";
}

StageLock::StageLock(fs::path file, std::string token, StageLockOptions options)
    : m_file(std::move(file)), m_token(std::move(token)), m_options(options) {
    m_renewer = std::thread([this] { renewLoop(); });
}

StageLock::~StageLock() {
    {
        std::lock_guard<std::mutex> g(m_mutex);
        m_stop = true;
    }
    m_wake.notify_all();
    m_renewer.join();
    try {
        if (tokenOf(readLock(m_file)) == m_token) ::unlink(m_file.c_str());
    } catch (const std::exception&) {
        // A lock that cannot be read is left; its lease runs out and a waiter takes it over.
    }
}

json StageLock::content() const {
    return {{"host", hostName()},
            {"pid", static_cast<long>(::getpid())},
            {"token", m_token},
            {"lease_s", m_options.leaseSeconds},
            {"lease_expires_unix", nowUnix() + m_options.leaseSeconds}};
}

void StageLock::renewLoop() {
    std::unique_lock<std::mutex> g(m_mutex);
    const auto period = std::chrono::duration<double>(m_options.leaseSeconds / 4);
    while (!m_wake.wait_for(g, period, [this] { return m_stop; })) {
        try {
            if (tokenOf(readLock(m_file)) != m_token) {
                m_lost = true;
                return;
            }
            replace(m_file, content());
        } catch (const std::exception&) {
            // A failed renewal (a full disk, an NFS hiccup) is retried at the next period; if
            // they keep failing the lease runs out and a waiter takes over (a duplicate
            // computation, not a wrong output).
        }
    }
}

std::unique_ptr<StageLock> StageLock::acquire(const fs::path& lockFile, const std::function<bool()>& done,
                                              const StageLockOptions& options,
                                              const std::function<void(const json&)>& waiting,
                                              const std::function<void(const json&, const std::string&)>& takeover) {
    std::string announced;  // the holder we said we wait for
    for (;;) {
        if (done()) return nullptr;
        const std::string token = newToken();
        const json mine = {{"host", hostName()},
                           {"pid", static_cast<long>(::getpid())},
                           {"token", token},
                           {"lease_s", options.leaseSeconds},
                           {"lease_expires_unix", nowUnix() + options.leaseSeconds}};
        if (tryCreate(lockFile, mine)) {
            std::unique_ptr<StageLock> lock(new StageLock(lockFile, token, options));
            // The holder before us may have installed the output just before releasing.
            if (done()) return nullptr;  // releases the lock
            return lock;
        }
        const std::optional<json> held = readLock(lockFile);
        if (!held) continue;  // released since: try again at once
        std::string why = staleReason(*held, nowUnix());
        if (why == "it is unreadable") {
            // Not a lock this code wrote: stale once it is older than a lease.
            std::error_code ec;
            const auto written = fs::last_write_time(lockFile, ec);
            const double age =
                ec ? 0.0 : std::chrono::duration<double>(fs::file_time_type::clock::now() - written).count();
            why = age > options.leaseSeconds ? fmt::format("it is unreadable and {:.0f} s old", age) : "";
        }
        if (!why.empty()) {
            if (takeover) takeover(*held, why);
            replace(lockFile, mine);
            sleepFor(options.settleSeconds);
            if (tokenOf(readLock(lockFile)) == token) {
                std::unique_ptr<StageLock> lock(new StageLock(lockFile, token, options));
                if (done()) return nullptr;
                return lock;
            }
            continue;  // another waiter took it over after us: it holds the lock
        }
        const std::string holder = tokenOf(held);
        if (holder != announced) {
            if (waiting) waiting(*held);
            announced = holder;
        }
        sleepFor(options.pollSeconds);
    }
}

}  // namespace rockslide
