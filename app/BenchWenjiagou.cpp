#include "BenchWenjiagou.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dem/bench/AvalancheScenario.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Runner.hpp"

namespace rockslide {

int runWenjiagouBench(const Registry& registry, const WenjiagouBenchRequest& req) {
    // The config's stages up to simulate, under a run name of its own.
    const ResolvedConfig cfg = loadConfig(req.config, registry, req.overrides);
    const auto sim = std::find(cfg.stages.begin(), cfg.stages.end(), "simulate");
    if (sim == cfg.stages.end())
        throw ConfigError(req.config.string(), "stages", "has no simulate stage", "bench a config that simulates");
    std::string stages;
    for (auto it = cfg.stages.begin(); it != sim + 1; ++it) stages += (stages.empty() ? "" : ", ") + *it;
    RunRequest run;
    run.configFile = req.config;
    run.overrides = req.overrides;
    run.overrides.push_back("run=" + cfg.runName + "-bench");
    run.overrides.push_back("stages=[" + stages + "]");
    run.from = "simulate";
    run.threads = req.threads;
    const RunReport report = Runner(registry).run(run);
    const auto& outcome = report.stages.back();
    const std::filesystem::path summaryFile = outcome.dir / "summary.json";
    std::ifstream in(summaryFile);
    if (!in) throw IoError(summaryFile.string(), "cannot be read", "rerun the bench");
    const nlohmann::json s = nlohmann::json::parse(in);
    const double rate = s.at("particle_steps_per_s").get<double>();
    std::cout << fmt::format("config={} particles={} steps={} simulated_time_s={:.2f} loop_time_s={:.3f} "
                             "neighbour_rebuilds={} timestep_end_s={:.4g}\n",
                             req.config.string(), s.at("n_particles").get<long>(), s.at("loop_steps").get<long>(),
                             s.at("simulated_time_s").get<double>(), s.at("loop_time_s").get<double>(),
                             s.at("neighbour_rebuilds").get<long>(), s.at("timestep_s").get<double>());
    std::cout << fmt::format("wenjiagou-bench threads={} particle_steps_per_s={:.4g}\n", s.at("threads").get<int>(), rate);
    if (req.avalanche) {
        const auto a = dem::bench::runAvalanche(req.avalancheData, req.threads, req.avalancheSteps);
        std::cout << fmt::format("avalanche-bench threads={} particle_steps_per_s={:.4g} state_hash={:016x}\n", a.threads,
                                 a.particleStepsPerSecond, a.stateHash);
        std::cout << fmt::format("ratio avalanche_over_wenjiagou={:.3f}\n", a.particleStepsPerSecond / rate);
    }
    return 0;
}

}  // namespace rockslide
