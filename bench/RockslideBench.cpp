// rockslide-bench avalanche --threads T [--steps N] [--data DIR] [--skin S]
// Prints the peers' comparison line: avalanche-bench threads=T particle_steps_per_s=X
// rockslide-bench cores A B: the cache-line round trip between two cores (see below).
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <unistd.h>

#include "dem/OpenMpWaitPolicy.hpp"
#include "dem/bench/AvalancheScenario.hpp"

namespace {

// rockslide-bench cores A B: the round trip of one cache line between two threads pinned to
// cores A and B (a flag passed back and forth 200,000 times). What a barrier and every datum
// one thread writes and the other reads cost depends on it: on a virtual machine it changes
// when the host moves the two cores (this project's machine gave 410 ns at times), and a
// 2-thread figure with it.
int coreRoundTrip(int a, int b) {
    if (a == b) {  // two spinning threads on one core would take turns by time slices
        std::fprintf(stderr, "rockslide-bench cores: name two different cores\n");
        return 2;
    }
    alignas(64) static std::atomic<int> flag{0};
    constexpr int n = 200000;
    auto pin = [](int c) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(c, &set);
        return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
    };
    bool pinnedB = false;  // written by the other thread, read after join()
    std::thread other([&] {
        pinnedB = pin(b);
        for (int k = 0; k < n; ++k) {
            while (flag.load(std::memory_order_acquire) != 1) {
            }
            flag.store(0, std::memory_order_release);
        }
    });
    const bool pinnedA = pin(a);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) {
        flag.store(1, std::memory_order_release);
        while (flag.load(std::memory_order_acquire) != 0) {
        }
    }
    const auto t1 = std::chrono::steady_clock::now();
    other.join();
    if (!pinnedA || !pinnedB) {
        std::fprintf(stderr, "rockslide-bench cores: cannot pin threads to cores %d and %d\n", a, b);
        return 1;
    }
    std::printf("cores=%d,%d cache_line_round_trip_ns=%.0f\n", a, b,
                std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace rockslide::dem;
    if (argc == 4 && std::string(argv[1]) == "cores") return coreRoundTrip(std::atoi(argv[2]), std::atoi(argv[3]));
    ensureBoundedOpenMpWait(argv);
    if (argc < 2 || std::string(argv[1]) != "avalanche") {
        std::fprintf(stderr, "usage: rockslide-bench avalanche --threads T [--steps N] [--data DIR] [--skin S] [--resume CKPT] [--save CKPT]\n"
                             "       rockslide-bench cores A B   (cache-line round trip between cores A and B)\n");
        return 2;
    }
    int threads = 1;
    long steps = 20000;
    double skin = 3.0;
    std::filesystem::path data = bench::defaultAvalancheData();
    std::filesystem::path resume, save;
    for (int a = 2; a < argc; ++a) {
        const std::string k = argv[a];
        if (a + 1 >= argc) {
            std::fprintf(stderr, "option %s needs a value\n", k.c_str());
            return 2;
        }
        const char* v = argv[++a];
        if (k == "--threads") threads = std::atoi(v);
        else if (k == "--steps") steps = std::atol(v);
        else if (k == "--data") data = v;
        else if (k == "--skin") skin = std::atof(v);
        else if (k == "--resume") resume = v;
        else if (k == "--save") save = v;
        else {
            std::fprintf(stderr, "unknown option %s\n", k.c_str());
            return 2;
        }
    }
    if (threads < 1 || steps < 1) {
        std::fprintf(stderr, "--threads and --steps must be >= 1\n");
        return 2;
    }
    try {
        const auto r = bench::runAvalanche(data, threads, steps, skin, resume, save);
        std::printf("particles=%zu steps=%lld loop_time_s=%.3f rebuilds=%lld Z=%.3f bytes_per_particle=%.0f\n",
                    r.particles, static_cast<long long>(r.steps), r.loopSeconds,
                    static_cast<long long>(r.rebuilds), r.coordinationNumber, r.bytesPerParticle);
        std::printf("list_pairs_per_particle=%.2f wall_candidates_per_particle=%.2f wall_contacts_per_particle=%.2f\n",
                    r.pairsPerParticle, r.wallCandidatesPerParticle, r.wallContactsPerParticle);
        std::printf("omp_wait_policy=%s gomp_spincount=%s\n", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "default",
                    std::getenv("GOMP_SPINCOUNT") ? std::getenv("GOMP_SPINCOUNT") : "default");
        std::printf("mean_downslope_velocity_m_s=%.3f (peers at step 20000: 31.2)\n", r.meanDownslopeVelocity);
        std::printf("state_hash=%016llx\n", static_cast<unsigned long long>(r.stateHash));
        std::printf("avalanche-bench threads=%d particle_steps_per_s=%.4g\n", r.threads, r.particleStepsPerSecond);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "rockslide-bench: %s\n", e.what());
        return 1;
    }
    return 0;
}
