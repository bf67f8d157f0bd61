// The parts of the sweep that touch files and the pipeline (kept apart from the bookkeeping in
// Sweep.cpp so that can be tested without running pipelines).
#include <chrono>
#include <cmath>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "stages/analyse/Sweep.hpp"

namespace rockslide {

namespace {
nlohmann::json num(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

SweepSpec loadSweepSpec(const std::filesystem::path& file) {
    return parseSweepSpec(readFile(file), file);
}

MetricFunction pipelineMetricFunction(const Registry& registry, const std::filesystem::path& baseConfig,
                                      int threads) {
    return [&registry, baseConfig, threads](const std::vector<std::string>& overrides,
                                            const std::string& runName) {
        const auto t0 = std::chrono::steady_clock::now();
        ResolvedConfig config = loadConfig(baseConfig, registry, overrides);
        // Each variant gets its own outputs/<run>/ links; the keyed stage folders are shared.
        config.runName = runName;
        config.resolved["run"] = runName;
        RunRequest request;
        request.configFile = baseConfig;
        request.overrides = overrides;
        request.threads = threads;
        const RunReport report = Runner(registry).run(config, request);
        std::filesystem::path analyseDir;
        for (const auto& s : report.stages)
            if (s.stage == "analyse") analyseDir = s.dir;
        if (analyseDir.empty())
            throw ConfigError(baseConfig.string(), "stages", "the pipeline has no 'analyse' stage",
                              "add analyse to the config's stages so the sweep can read metrics.json");
        nlohmann::json metrics = nlohmann::json::parse(readFile(analyseDir / "metrics.json"));
        metrics["wall_time_s"] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        metrics["run_dir"] = report.runDir.string();
        return metrics;
    };
}

void writeSweep(const SweepResult& r, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    writeFileAtomic(dir / "table4.csv", table4Csv(r));
    writeFileAtomic(dir / "table4.md", table4Markdown(r));
    nlohmann::json j = {{"field_runout_m", r.fieldRunout}, {"field_fall_height_m", r.fieldFallHeight},
                        {"rows", nlohmann::json::array()}, {"trends", nlohmann::json::array()}};
    for (const auto& row : r.rows)
        j["rows"].push_back({{"parameter", row.parameter}, {"value", row.value}, {"display_value", row.displayValue},
                             {"display_unit", row.displayUnit}, {"run", row.runName}, {"runout_m", row.runout},
                             {"fall_height_m", row.fallHeight}, {"paper_runout_m", num(row.paperRunout)},
                             {"paper_fall_height_m", num(row.paperFallHeight)}, {"wall_time_s", num(row.wallTime)}});
    for (const auto& t : r.trends)
        j["trends"].push_back({{"parameter", t.parameter}, {"expected", t.expected}, {"holds", t.holds},
                               {"runouts", t.detail}});
    writeFileAtomic(dir / "table4.json", j.dump(2) + "\n");
}

}  // namespace rockslide
