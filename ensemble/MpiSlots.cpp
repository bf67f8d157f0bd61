// Rank 0 sends a job as one message of NUL-separated strings (its index, its log, its argv);
// a serving rank answers with three doubles (index, exit code, seconds). Both sides poll
// (MPI_Iprobe, waitpid WNOHANG) every few milliseconds: a pipeline run lasts seconds to hours.
#include "ensemble/MpiSlots.hpp"

// The C API only: without these, Open MPI's mpi.h also declares its deprecated C++ bindings,
// which need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"

namespace rockslide::mpi {

namespace {

enum Tag : int { kJob = 1, kDone = 2, kStop = 3 };

constexpr auto kPoll = std::chrono::milliseconds(5);

void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS) throw Error(fmt::format("MPI: {} failed (code {})", what, rc));
}

std::string packJob(std::size_t index, const ProcessJob& job) {
    std::string b = std::to_string(index);
    b += '\0';
    b += job.log.string();
    for (const auto& a : job.argv) {
        b += '\0';
        b += a;
    }
    return b;
}

std::pair<std::size_t, ProcessJob> unpackJob(const std::string& b) {
    std::vector<std::string> parts;
    std::size_t pos = 0;
    for (;;) {
        const std::size_t end = b.find('\0', pos);
        parts.push_back(b.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
        if (end == std::string::npos) break;
        pos = end + 1;
    }
    if (parts.size() < 3) throw Error("MPI: a malformed job message");
    ProcessJob job;
    job.log = parts[1];
    job.argv.assign(parts.begin() + 2, parts.end());
    return {static_cast<std::size_t>(std::stoull(parts[0])), job};
}

void sendDone(std::size_t index, const ProcessOutcome& o) {
    const double msg[3] = {static_cast<double>(index), static_cast<double>(o.exitCode), o.seconds};
    check(MPI_Send(msg, 3, MPI_DOUBLE, 0, kDone, MPI_COMM_WORLD), "MPI_Send");
}

// Rank 0's view: `jobs` slots on each of `size` ranks; its own run locally.
class RankSlots : public ProcessSlots {
  public:
    RankSlots(int size, int jobs) : m_local(jobs), m_size(size), m_jobs(jobs), m_busy(size, 0) {
        m_local.addEnvironment("ROCKSLIDE_MPI_RANK=0");
    }

    int capacity() const override { return m_size * m_jobs; }

    std::size_t running() const override {
        std::size_t n = 0;
        for (int b : m_busy) n += static_cast<std::size_t>(b);
        return n;
    }

    std::string describe() const override { return fmt::format("{} ranks x {} at a time", m_size, m_jobs); }

    // The least busy rank, the lowest rank among equals: with one job per rank and as many runs
    // as ranks, every rank gets one.
    void start(std::size_t index, const ProcessJob& job) override {
        int r = 0;
        for (int k = 1; k < m_size; ++k)
            if (m_busy[k] < m_busy[r]) r = k;
        if (r == 0) {
            m_local.start(index, job);
        } else {
            const std::string msg = packJob(index, job);
            check(MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, r, kJob, MPI_COMM_WORLD), "MPI_Send");
        }
        ++m_busy[r];
    }

    std::pair<std::size_t, ProcessOutcome> waitAny() override {
        if (running() == 0) throw Error("runProcesses: waiting with no child running");
        for (;;) {
            std::pair<std::size_t, ProcessOutcome> ended;
            if (m_busy[0] > 0 && m_local.poll(ended)) {
                --m_busy[0];
                return ended;
            }
            int flag = 0;
            MPI_Status status;
            check(MPI_Iprobe(MPI_ANY_SOURCE, kDone, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
            if (flag) {
                double msg[3];
                check(MPI_Recv(msg, 3, MPI_DOUBLE, status.MPI_SOURCE, kDone, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
                      "MPI_Recv");
                --m_busy[status.MPI_SOURCE];
                ProcessOutcome o;
                o.exitCode = static_cast<int>(msg[1]);
                o.seconds = msg[2];
                return {static_cast<std::size_t>(msg[0]), o};
            }
            std::this_thread::sleep_for(kPoll);
        }
    }

  private:
    LocalSlots m_local;
    int m_size, m_jobs;
    std::vector<int> m_busy;  // children running per rank
};

}  // namespace

bool launchedAsRank() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

Session::Session() {
    check(MPI_Init(nullptr, nullptr), "MPI_Init");
    MPI_Comm_rank(MPI_COMM_WORLD, &m_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &m_size);
}

Session::~Session() {
    if (m_rank == 0)
        for (int r = 1; r < m_size; ++r) MPI_Send(nullptr, 0, MPI_CHAR, r, kStop, MPI_COMM_WORLD);
    MPI_Finalize();
}

std::shared_ptr<ProcessSlots> Session::slots(int jobs) {
    if (m_rank != 0) throw Error("MPI: only rank 0 hands out runs");
    if (jobs < 1) throw Error(fmt::format("runProcesses: jobs must be >= 1 (got {})", jobs));
    if (m_size == 1) return std::make_shared<LocalSlots>(jobs);
    return std::make_shared<RankSlots>(m_size, jobs);
}

int Session::serve(int jobs) {
    LocalSlots local(jobs);
    local.addEnvironment("ROCKSLIDE_MPI_RANK=" + std::to_string(m_rank));
    bool stop = false;
    while (!stop || local.running() > 0) {
        bool idle = true;
        std::pair<std::size_t, ProcessOutcome> ended;
        while (local.running() > 0 && local.poll(ended)) {
            sendDone(ended.first, ended.second);
            idle = false;
        }
        int flag = 0;
        MPI_Status status;
        if (!stop) check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
        if (flag) {
            idle = false;
            int count = 0;
            MPI_Get_count(&status, MPI_CHAR, &count);
            std::string msg(static_cast<std::size_t>(count), '\0');
            check(MPI_Recv(msg.data(), count, MPI_CHAR, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
                  "MPI_Recv");
            if (status.MPI_TAG == kStop) {
                stop = true;
            } else {
                const auto [index, job] = unpackJob(msg);
                try {
                    local.start(index, job);
                } catch (const std::exception& e) {
                    // Reported as a failed run whose log says why (exit 127, as a shell's
                    // "command not found"): rank 0 names it with the others.
                    std::ofstream(job.log) << "rockslide: error: rank " << m_rank << ": " << e.what() << "\n";
                    ProcessOutcome o;
                    o.exitCode = 127;
                    sendDone(index, o);
                }
            }
        }
        if (idle) std::this_thread::sleep_for(kPoll);
    }
    return 0;
}

}  // namespace rockslide::mpi
