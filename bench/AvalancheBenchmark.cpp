// Google Benchmark of avalanche-bench: 500 steps of the dense phase-free start per iteration.
#include <benchmark/benchmark.h>

#include "dem/bench/AvalancheScenario.hpp"

static void avalanche(benchmark::State& state) {
    using namespace rockslide::dem;
    auto sim = bench::makeAvalanche(bench::defaultAvalancheData(), static_cast<int>(state.range(0)));
    sim->run(1);
    for (auto _ : state) sim->run(500);
    state.counters["particle_steps_per_s"] = benchmark::Counter(
        static_cast<double>(sim->size()) * 500.0 * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate);
}
BENCHMARK(avalanche)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
