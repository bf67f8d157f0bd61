#pragma once
// The paper's Table 4 parameter study and the wall-friction back-analysis, as library functions
// the CLI wires to `rockslide sweep CONFIG` and `rockslide backanalyse CONFIG --target-runout M`.
//
// A sweep file (configs/sweep-table4.yaml) names a base pipeline config and groups of variants;
// each variant is the base config with `--set key=value` overrides for one parameter. Variants
// run through the make-style Runner, so stages whose key does not change (terrain, source) are
// shared, and each variant's analyse/metrics.json gives run-out and fall height.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ensemble/RootFinder.hpp"

namespace rockslide {

class Registry;
class ProcessSlots;

struct SweepVariant {
    double value = 0;            // SI, as set in the config
    double paperRunout = 0;      // m (NaN if the paper gives none)
    double paperFallHeight = 0;  // m
};

struct SweepGroup {
    std::string parameter;          // "wall friction"
    std::vector<std::string> keys;  // config keys set to the value ("simulate.wall_friction")
    std::string unit;               // SI unit of `value`
    std::string displayUnit;        // unit in the table ("MPa")
    double displayScale = 1;        // table value = value * displayScale
    std::string trend;  // expected run-out trend with value: "decreasing", "increasing", ""
    std::vector<SweepVariant> variants;
};

struct SweepSpec {
    std::filesystem::path file;        // the sweep file (absolute)
    std::filesystem::path baseConfig;  // absolute
    std::vector<std::string> baseOverrides;
    std::string runPrefix = "table4";
    std::string runoutField = "runout_m";               // metrics.json field used as run-out
    std::string fallHeightField = "fall_height_m";      // and as fall height
    double fieldRunout = 4170, fieldFallHeight = 1360;  // Huang (2010)
    std::vector<SweepGroup> groups;
};

// Reads and checks a sweep file; throws ConfigError naming the file and key.
SweepSpec loadSweepSpec(const std::filesystem::path& file);
SweepSpec parseSweepSpec(const std::string& yamlText, const std::filesystem::path& file);

// One pipeline run: the overrides and a run name in, that run's metrics.json (plus "wall_time_s")
// out. The real one runs the pipeline; tests pass a double.
using MetricFunction = std::function<nlohmann::json(const std::vector<std::string>& overrides,
                                                    const std::string& runName)>;

// Runs the base config with overrides through rockslide::Runner and reads analyse/metrics.json.
MetricFunction pipelineMetricFunction(const Registry& registry,
                                      const std::filesystem::path& baseConfig, int threads = 0);

// Several pipeline runs at once: the requests in, each run's metrics (as MetricFunction's) out,
// in the requests' order.
struct MetricRequest {
    std::vector<std::string> overrides;
    std::string runName;
};
using MetricBatch = std::function<std::vector<nlohmann::json>(const std::vector<MetricRequest>&)>;

// One request after another through `metrics`, in this process.
MetricBatch serialMetricBatch(MetricFunction metrics);

// How `rockslide sweep|backanalyse --jobs N` runs its pipelines: each run one child
// `rockslide run BASE --set ... --set run=NAME [--threads T]` (ensemble/ProcessPool.hpp), `jobs`
// at a time, its log in <logDir>/<run>.log. Children that need the same stage key compute it
// once (the stage lock, pipeline/StageLock.hpp). Runs of equal effective options (the best fit
// repeated in every Table 4 group) go in a second pass, after the others, where they only link
// what the first made instead of holding a slot while they wait on its lock. The numbers do not
// depend on `jobs`: each run is the same process with the same threads whatever runs beside it.
// A failed run fails the batch after every run has ended (naming the run, its error and log);
// the finished runs' stages stay in the cache, so running the command again runs only the rest.
struct ProcessBatchOptions {
    int jobs = 1;        // processes at once, >= 1 (when `slots` is null)
    // Where the runs go (ensemble/ProcessPool.hpp): the ranks of an mpirun job
    // (ensemble/MpiSlots.hpp); null: `jobs` processes on this machine.
    std::shared_ptr<ProcessSlots> slots;
    int threads = 0;     // threads per run; 0: the config's
    std::filesystem::path logDir;
    std::string stage = "sweep";   // the progress line's name
    std::string what = "variants";  // what the progress line counts
    std::filesystem::path executable;  // empty: this executable (ProcessPool's selfExecutable)
};
MetricBatch processMetricBatch(const Registry& registry, const std::filesystem::path& baseConfig,
                               ProcessBatchOptions options);

struct SweepRow {
    std::string parameter, displayUnit, runName;
    double value = 0, displayValue = 0;
    double runout = 0, fallHeight = 0, paperRunout = 0, paperFallHeight = 0;
    double wallTime = 0;
};

struct TrendCheck {
    std::string parameter, expected;
    bool holds = false;
    std::string detail;  // the run-outs in order
};

struct SweepResult {
    std::vector<SweepRow> rows;
    std::vector<TrendCheck> trends;
    double fieldRunout = 0, fieldFallHeight = 0;
    std::string runoutField, fallHeightField;  // the metrics.json fields used
};

// Runs every variant through `metrics` (one batch, rows in file order) and checks the trends.
SweepResult runSweep(const SweepSpec& spec, const MetricBatch& metrics);
SweepResult runSweep(const SweepSpec& spec, const MetricFunction& metrics);
std::string table4Csv(const SweepResult& result);
std::string table4Markdown(const SweepResult& result);
// Writes table4.csv, table4.md and table4.json into `dir` (atomically).
void writeSweep(const SweepResult& result, const std::filesystem::path& dir);

// Back-analysis: the wall friction whose run-out matches a field value.
struct BackAnalysisOptions {
    std::vector<std::string> keys = {"simulate.wall_friction"};
    double lower = 0.1, upper = 0.4;  // friction bracket
    double targetRunout = 4170;       // m
    double runoutTolerance = 10;      // m: stop when |run-out - target| <= this
    double frictionTolerance = 1e-3;  // stop when the bracket is this narrow
    int maxRuns = 8;
    // Friction values per round of the batched Illinois search (ensemble/RootFinder.hpp): the
    // runs of a round can go side by side. The answer depends on the batch, never on --jobs.
    int batch = 2;
    // Travel along the thalweg: on our reconstruction the path is the field run-out long.
    std::string runoutField = "path_runout_m";
    std::string runPrefix = "backanalysis";
    std::vector<std::string> baseOverrides;
};

struct BackAnalysisResult {
    double friction = 0, runout = 0, error = 0;  // error = run-out - target (m)
    bool converged = false;
    RootResult root;
    std::vector<std::pair<double, double>> runs;  // (friction, run-out)
    double targetRunout = 0;
    int batch = 1;  // friction values per round
    nlohmann::json toJson() const;
    std::string markdown() const;
};

BackAnalysisResult backAnalyse(const BackAnalysisOptions& options, const MetricBatch& metrics);
BackAnalysisResult backAnalyse(const BackAnalysisOptions& options, const MetricFunction& metrics);

// How runTable4 and runBackAnalysis run their pipelines.
struct EnsembleRunOptions {
    int threads = 0;  // per pipeline run; 0: the config's
    // 0: in this process, one run after another (the library's default; what tests with stages
    // of their own use). N >= 1: N child `rockslide run` processes at a time (the CLI's --jobs).
    int jobs = 0;
    // Not null: the child runs go to these slots instead (the ranks of an mpirun job).
    std::shared_ptr<ProcessSlots> slots;
    std::filesystem::path outDir;  // empty: <output_dir>/<run_prefix>/
};

// `rockslide sweep SWEEP_FILE`: loads every variant's config first (a bad key fails before any
// simulation runs), runs them, writes table4.{csv,md,json} into `outDir` (empty: the base
// config's <output_dir>/<run_prefix>/) and returns the result.
// `overrides` are added to the sweep file's `set` (the CLI's --set).
SweepResult runTable4(const std::filesystem::path& sweepFile, const Registry& registry,
                      const EnsembleRunOptions& run = {}, const std::vector<std::string>& overrides = {});
// `rockslide backanalyse CONFIG --target-runout M`: checks both bracket configs load, runs the
// search, writes backanalysis.{json,md} into `outDir` (empty: <output_dir>/<run_prefix>/).
BackAnalysisResult runBackAnalysis(const std::filesystem::path& config, const Registry& registry,
                                   const BackAnalysisOptions& options, const EnsembleRunOptions& run = {});

}  // namespace rockslide
