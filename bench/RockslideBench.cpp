// rockslide-bench avalanche --threads T [--steps N] [--data DIR] [--skin S]
// Prints the peers' comparison line: avalanche-bench threads=T particle_steps_per_s=X
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <unistd.h>

#include "dem/OpenMpWaitPolicy.hpp"
#include "dem/bench/AvalancheScenario.hpp"

int main(int argc, char** argv) {
    using namespace rockslide::dem;
    ensureBoundedOpenMpWait(argv);
    if (argc < 2 || std::string(argv[1]) != "avalanche") {
        std::fprintf(stderr, "usage: rockslide-bench avalanche --threads T [--steps N] [--data DIR] [--skin S] [--resume CKPT] [--save CKPT]\n");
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
