#pragma once
// The lock that makes one process compute a stage key while others that need the same key
// wait for it: processes of a `--jobs N` sweep, or machines sharing an output folder over NFS.
//
// <output_dir>/.stages/<stage>-<key12>.lock is a small JSON file: host, PID, a token unique to
// this holder and the lease expiry (seconds since the Unix epoch, UTC).
// - Taking a free lock: the content is written to <lock>.tmp-<host>-<pid> and hard-linked to
//   the lock's name; link(2) fails with EEXIST when the name exists, atomically, on local
//   filesystems and NFS alike (O_CREAT|O_EXCL is atomic on NFSv3+ too, but would leave a moment
//   in which the lock exists and is still empty; a link never shows a half-written lock).
// - Holding: a thread renews the lease every lease/4 by renaming a fresh copy over the lock.
//   A thread, not the stage's progress callbacks: not every stage reports progress (meshing,
//   GDAL reads), and a renewal must not depend on how often a stage happens to call back.
// - Stale: the lease has expired (a dead host, a process stopped too long), or the holder is on
//   this host and its PID no longer exists (a killed run; no need to wait for the lease). A
//   waiter takes a stale lock over by renaming its own fresh lock over it (atomic), waits a
//   settle interval and reads the lock back: if another waiter's rename came after its own, that
//   one holds the lock and this one goes back to waiting. The window this leaves (a waiter
//   stopped between reading the stale lock and renaming, for longer than the settle interval)
//   costs at most one duplicate computation of a stage, never a wrong output: a stage's outputs
//   are a function of its key, and the keyed folder is installed by one rename.
// - Clocks: a lease is compared with the waiter's clock, so hosts must agree on the time to
//   well within the lease (NTP keeps them within milliseconds; the default lease is 120 s).
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

namespace rockslide {

struct StageLockOptions {
    double leaseSeconds = 120;  // a holder that stops renewing is presumed dead after this
    double pollSeconds = 0.5;   // how often a waiter looks at the output and the lock
    double settleSeconds = 1;   // after a takeover, how long before the lock is read back
};

class StageLock {
public:
    // Blocks until this process holds `lockFile` (returned) or `done()` is true (nullptr: the
    // output the lock guards is complete, made by another process). `waiting(holder)` is called
    // once when the lock is found held by a live holder (to log whom we wait for); `takeover`
    // once per stale lock taken over, with the stale lock's content and why it is stale.
    static std::unique_ptr<StageLock> acquire(
        const std::filesystem::path& lockFile, const std::function<bool()>& done,
        const StageLockOptions& options = {},
        const std::function<void(const nlohmann::json& holder)>& waiting = {},
        const std::function<void(const nlohmann::json& stale, const std::string& why)>& takeover = {});

    // Stops renewing and removes the lock if it is still this holder's.
    ~StageLock();
    StageLock(const StageLock&) = delete;
    StageLock& operator=(const StageLock&) = delete;

    // True when a renewal found the lock taken over by another process (this one was presumed
    // dead): the work goes on, and the output is installed only if nobody installed it first.
    bool lost() const { return m_lost.load(); }
    const std::filesystem::path& file() const { return m_file; }

    // Why the lock `content` is stale ("" when its holder may be alive), judged at `nowUnix`.
    static std::string staleReason(const nlohmann::json& content, double nowUnix);

private:
    StageLock(std::filesystem::path file, std::string token, StageLockOptions options);
    nlohmann::json content() const;
    void renewLoop();

    std::filesystem::path m_file;
    std::string m_token;
    StageLockOptions m_options;
    std::atomic<bool> m_lost{false};
    std::mutex m_mutex;
    std::condition_variable m_wake;
    bool m_stop = false;
    std::thread m_renewer;
};

}  // namespace rockslide
