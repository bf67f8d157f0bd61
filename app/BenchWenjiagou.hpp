#pragma once
// `rockslide bench wenjiagou`: the throughput of the workload users run, a config's bonded
// avalanche (configs/reduced.yaml by default), measured by the simulate stage itself: its
// summary's particles (fixed ones included) x steps / loop time. The terrain and source stages
// are the pipeline's, cached as for any run; simulate runs afresh each time, under the run name
// <config's run>-bench, and stops there. With `avalanche`, the engine benchmark's scenario
// (docs/bench-scenario.md) runs in the same go on the same threads, and the ratio of the two
// rates is printed (bench/README.md, "The workload").
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/Registry.hpp"

namespace rockslide {

struct WenjiagouBenchRequest {
    std::filesystem::path config;
    int threads = 1;
    std::vector<std::string> overrides;  // --set key.path=value
    bool avalanche = false;              // also time the engine benchmark's scenario
    std::filesystem::path avalancheData;
    long avalancheSteps = 20000;
};

// Prints the result lines on stdout; returns the process exit code.
int runWenjiagouBench(const Registry& registry, const WenjiagouBenchRequest& req);

}  // namespace rockslide
