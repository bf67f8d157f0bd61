// The parts of the sweep that touch files and the pipeline (kept apart from the bookkeeping in
// Sweep.cpp so that can be tested without running pipelines).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "ensemble/ProcessPool.hpp"
#include "pipeline/AtomicFile.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/JsonNumber.hpp"
#include "pipeline/Progress.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "ensemble/Sweep.hpp"

namespace rockslide {

namespace fs = std::filesystem;

SweepSpec loadSweepSpec(const std::filesystem::path& file) {
    return parseSweepSpec(readFile(file), file);
}

MetricFunction pipelineMetricFunction(const Registry& registry,
                                      const std::filesystem::path& baseConfig, int threads) {
    return [&registry, baseConfig, threads](const std::vector<std::string>& overrides,
                                            const std::string& runName) {
        const auto t0 = std::chrono::steady_clock::now();
        // Each variant gets its own outputs/<run>/ links; the keyed stage folders are shared.
        std::vector<std::string> all = overrides;
        all.push_back("run=" + runName);
        const ResolvedConfig config = loadConfig(baseConfig, registry, all);
        RunRequest request;
        request.configFile = baseConfig;
        request.overrides = all;
        request.threads = threads;
        const RunReport report = Runner(registry).run(config, request);
        std::filesystem::path analyseDir;
        for (const auto& s : report.stages)
            if (s.stage == "analyse") analyseDir = s.dir;
        if (analyseDir.empty())
            throw ConfigError(
                baseConfig.string(), "stages", "the pipeline has no 'analyse' stage",
                "add analyse to the config's stages so the sweep can read metrics.json");
        nlohmann::json metrics = nlohmann::json::parse(readFile(analyseDir / "metrics.json"));
        metrics["wall_time_s"] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        metrics["run_dir"] = report.runDir.string();
        return metrics;
    };
}

namespace {

// What makes two runs compute the same stages: the stage list and every stage's resolved
// options (the run name aside).
std::string effectiveOptions(const ResolvedConfig& c) {
    std::string id = c.outputDir.string();
    for (const auto& s : c.stages) id += "\n" + s + " " + c.options.at(s).json().dump();
    return id;
}

}  // namespace

MetricBatch processMetricBatch(const Registry& registry, const fs::path& baseConfig, ProcessBatchOptions o) {
    if (!o.slots) {
        if (o.jobs < 1) throw ConfigError("--jobs", "--jobs", fmt::format("must be >= 1 (got {})", o.jobs));
        o.slots = std::make_shared<LocalSlots>(o.jobs);
    }
    if (o.executable.empty()) o.executable = selfExecutable();
    return [&registry, baseConfig, o](const std::vector<MetricRequest>& list) {
        std::vector<ProcessJob> jobs;
        std::vector<fs::path> runDirs;
        std::vector<std::size_t> first, repeats;  // indices of the first pass and the second
        std::map<std::string, std::size_t> seen;
        for (std::size_t i = 0; i < list.size(); ++i) {
            std::vector<std::string> all = list[i].overrides;
            all.push_back("run=" + list[i].runName);
            const ResolvedConfig c = loadConfig(baseConfig, registry, all);
            if (std::find(c.stages.begin(), c.stages.end(), "analyse") == c.stages.end())
                throw ConfigError(baseConfig.string(), "stages", "the pipeline has no 'analyse' stage",
                                  "add analyse to the config's stages so the sweep can read metrics.json");
            jobs.push_back(pipelineRunJob(o.executable, baseConfig, o.threads, all, o.logDir / (list[i].runName + ".log")));
            runDirs.push_back(c.outputDir / c.runName);
            (seen.emplace(effectiveOptions(c), i).second ? first : repeats).push_back(i);
        }
        std::vector<ProcessOutcome> outcomes(list.size());
        Progress progress(o.stage);
        progress.begin(o.slots->describe(), static_cast<double>(list.size()), o.what);
        std::size_t done = 0;
        for (const auto* pass : {&first, &repeats}) {
            std::vector<ProcessJob> batch;
            for (std::size_t i : *pass) batch.push_back(jobs[i]);
            const auto got = runProcesses(batch, *o.slots, [&](std::size_t k, const ProcessOutcome& out) {
                ++done;
                progress.update(static_cast<double>(done),
                                fmt::format("{} {}", list[(*pass)[k]].runName, out.exitCode == 0 ? "done" : "FAILED"));
            });
            for (std::size_t k = 0; k < pass->size(); ++k) outcomes[(*pass)[k]] = got[k];
        }
        progress.end(fmt::format("{}/{} {}", done, list.size(), o.what));
        std::string failures;
        int failed = 0;
        for (std::size_t i = 0; i < list.size(); ++i)
            if (outcomes[i].exitCode != 0 && failed++ == 0)
                failures = fmt::format("run '{}' failed: {}", list[i].runName, failureText(jobs[i], outcomes[i]));
        if (failed)
            throw Error(fmt::format("{}{}; the finished runs' stages are kept: running again runs only the rest",
                                    failures, failed > 1 ? fmt::format(" (and {} more)", failed - 1) : ""));
        std::vector<nlohmann::json> out;
        for (std::size_t i = 0; i < list.size(); ++i) {
            nlohmann::json m = nlohmann::json::parse(readFile(runDirs[i] / "analyse" / "metrics.json"));
            m["wall_time_s"] = outcomes[i].seconds;
            m["run_dir"] = runDirs[i].string();
            out.push_back(std::move(m));
        }
        return out;
    };
}

void writeSweep(const SweepResult& r, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    writeFileAtomic(dir / "table4.csv", table4Csv(r));
    writeFileAtomic(dir / "table4.md", table4Markdown(r));
    nlohmann::json j = {{"field_runout_m", r.fieldRunout},
                        {"field_fall_height_m", r.fieldFallHeight},
                        {"rows", nlohmann::json::array()},
                        {"trends", nlohmann::json::array()}};
    for (const auto& row : r.rows)
        j["rows"].push_back({{"parameter", row.parameter},
                             {"value", row.value},
                             {"display_value", row.displayValue},
                             {"display_unit", row.displayUnit},
                             {"run", row.runName},
                             {"runout_m", row.runout},
                             {"fall_height_m", row.fallHeight},
                             {"paper_runout_m", numberOrNull(row.paperRunout)},
                             {"paper_fall_height_m", numberOrNull(row.paperFallHeight)},
                             {"wall_time_s", numberOrNull(row.wallTime)}});
    for (const auto& t : r.trends)
        j["trends"].push_back({{"parameter", t.parameter},
                               {"expected", t.expected},
                               {"holds", t.holds},
                               {"runouts", t.detail}});
    writeFileAtomic(dir / "table4.json", j.dump(2) + "\n");
}

namespace {

std::vector<std::string> variantOverrides(const std::vector<std::string>& base,
                                          const std::vector<std::string>& keys, double value) {
    std::vector<std::string> o = base;
    for (const auto& k : keys) o.push_back(fmt::format("{}={:.17g}", k, value));
    return o;
}

}  // namespace

namespace {
MetricBatch ensembleBatch(const Registry& registry, const fs::path& config, const EnsembleRunOptions& run,
                          const fs::path& outDir, const std::string& stage, const std::string& what) {
    if (run.jobs <= 0 && !run.slots) return serialMetricBatch(pipelineMetricFunction(registry, config, run.threads));
    ProcessBatchOptions p;
    p.jobs = run.jobs;
    p.slots = run.slots;
    p.threads = run.threads;
    p.logDir = outDir / "logs";
    p.stage = stage;
    p.what = what;
    return processMetricBatch(registry, config, p);
}
}  // namespace

SweepResult runTable4(const fs::path& sweepFile, const Registry& registry, const EnsembleRunOptions& run,
                      const std::vector<std::string>& overrides) {
    SweepSpec spec = loadSweepSpec(sweepFile);
    spec.baseOverrides.insert(spec.baseOverrides.end(), overrides.begin(), overrides.end());
    // Validate every variant before the first (hours-long) run.
    ResolvedConfig base = loadConfig(spec.baseConfig, registry, spec.baseOverrides);
    for (const auto& g : spec.groups)
        for (const auto& v : g.variants)
            loadConfig(spec.baseConfig, registry,
                       variantOverrides(spec.baseOverrides, g.keys, v.value));
    const fs::path outDir = run.outDir.empty() ? base.outputDir / spec.runPrefix : run.outDir;
    SweepResult result =
        runSweep(spec, ensembleBatch(registry, spec.baseConfig, run, outDir, "sweep", "variants"));
    writeSweep(result, outDir);
    return result;
}

BackAnalysisResult runBackAnalysis(const fs::path& config, const Registry& registry,
                                   const BackAnalysisOptions& o, const EnsembleRunOptions& run) {
    ResolvedConfig base = loadConfig(config, registry, o.baseOverrides);
    loadConfig(config, registry, variantOverrides(o.baseOverrides, o.keys, o.lower));
    loadConfig(config, registry, variantOverrides(o.baseOverrides, o.keys, o.upper));
    const fs::path outDir = run.outDir.empty() ? base.outputDir / o.runPrefix : run.outDir;
    BackAnalysisResult r = backAnalyse(o, ensembleBatch(registry, config, run, outDir, "backanalyse", "runs"));
    fs::create_directories(outDir);
    writeFileAtomic(outDir / "backanalysis.json", r.toJson().dump(2) + "\n");
    writeFileAtomic(outDir / "backanalysis.md", r.markdown());
    return r;
}

}  // namespace rockslide
