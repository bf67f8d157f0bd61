// The rockslide command line: run a pipeline config, list stages and their options, sweeps,
// the back-analysis and the engine benchmark. The only code that knows every stage (through
// stages/StageList.cpp); the pipeline library below it knows none.
#include <sched.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchWenjiagou.hpp"
#include "dem/OpenMpWaitPolicy.hpp"
#include "dem/bench/AvalancheScenario.hpp"
#include "diagnosis/DiagnoseCommand.hpp"
#include "ensemble/MpiSlots.hpp"
#include "ensemble/Sweep.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Provenance.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "pipeline/StageError.hpp"
#include "stages/StageList.hpp"

namespace {
using namespace rockslide;

void printStages(const Registry& registry) {
    for (const Stage* s : registry.all()) {
        OptionSet opts;
        s->declareOptions(opts);
        std::cout << s->name() << " — " << s->summary() << "\n";
        for (const auto& o : opts.specs()) std::cout << "    " << o.describe() << "\n";
        std::cout << "\n";
    }
}

// `--jobs` when not given: measured on a 2-core machine (README, "Running ensembles"). Under
// mpirun, --jobs counts runs per rank and defaults to 1.
constexpr int kDefaultJobs = 2;

// The cores this process may run on: its affinity mask (mpirun binds each rank to one core by
// default, and the child runs inherit the binding), else every core.
int usableCores() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs of `sweep` and `backanalyse`: `jobs` child processes (0: kDefaultJobs, or 1 per rank
// under mpirun), each with `threads` (0: the config's when one job runs at a time on this
// machine, else the usable cores shared out).
rockslide::EnsembleRunOptions ensembleRun(int jobs, int threads, rockslide::mpi::Session* mpi) {
    rockslide::EnsembleRunOptions run;
    run.jobs = jobs > 0 ? jobs : mpi ? 1 : kDefaultJobs;
    run.threads = threads > 0 ? threads : run.jobs > 1 || mpi ? std::max(1, usableCores() / run.jobs) : 0;
    if (mpi) run.slots = mpi->slots(run.jobs);
    return run;
}

int runCommand(const Registry& registry, const RunRequest& req) {
    Runner runner(registry);
    const RunReport report = runner.run(req);
    if (req.validateOnly) {
        std::cout << fmt::format("{}: valid ({} stages, config hash {})\n", req.configFile.string(),
                                 report.stages.size(), report.config.hash.substr(0, 12));
        for (const auto& s : report.stages)
            std::cout << fmt::format("  {:<18} {}  {}\n", s.stage, s.key.substr(0, 12),
                                     s.status == StageOutcome::Status::UpToDate ? "up to date" : "would run");
        return 0;
    }
    int ran = 0;
    for (const auto& s : report.stages) ran += s.status == StageOutcome::Status::Ran;
    if (ran == 0)
        std::cerr << fmt::format("rockslide: nothing to do, all {} stages up to date in {}\n",
                                 report.stages.size(), report.runDir.string());
    else
        std::cerr << fmt::format("rockslide: ran {} of {} stages; outputs in {}\n", ran, report.stages.size(),
                                 report.runDir.string());
    return 0;
}
}  // namespace

int main(int argc, char** argv) {
    rockslide::dem::ensureBoundedOpenMpWait(argv);
    Registry registry;
    registerStages(registry);

    CLI::App app{"rockslide — discrete-element back-analysis of rock avalanches (" + codeVersionString() + ")"};
    app.require_subcommand(1);
    app.set_version_flag("--version", codeVersionString());

    RunRequest req;
    std::string config;
    auto* run = app.add_subcommand("run", "Run a pipeline config (only stale stages re-run)");
    run->add_option("config", config, "Pipeline config (YAML)")->required();
    run->add_option("--set", req.overrides, "Override an option: key.path=value (repeatable)");
    run->add_flag("--validate", req.validateOnly, "Check the config and report what would run; run nothing");
    run->add_option("--from", req.from, "Re-run this stage and every later one");
    run->add_option("--only", req.only, "Run just this stage (its inputs must be up to date)");
    run->add_flag("--force", req.force, "Re-run every stage");
    run->add_option("--threads", req.threads, "Threads, >= 1 (default: the config's threads, where 0 means all cores)");

    app.add_subcommand("stages", "List every stage and its options with units and help");

    std::string sweepFile;
    int sweepThreads = 0;
    auto* sweep = app.add_subcommand("sweep", "Run a parameter sweep (the paper's Table 4) and write table4.{md,csv}");
    sweep->add_option("sweep_file", sweepFile, "Sweep file, e.g. configs/sweep-table4.yaml")->required();
    sweep->add_option("--threads", sweepThreads,
                      "Threads per run, >= 1 (default: the config's with --jobs 1, else cores / jobs)");
    int sweepJobs = 0;
    std::vector<std::string> sweepSets;
    sweep->add_option("--jobs", sweepJobs, "Pipeline runs at once, each a child process (default: " + std::to_string(kDefaultJobs) + "; under mpirun, per rank, default 1)")
        ->check(CLI::PositiveNumber);
    sweep->add_option("--set", sweepSets, "Override an option of every variant: key.path=value (repeatable)");

    std::string baConfig;
    rockslide::BackAnalysisOptions ba;
    auto* back = app.add_subcommand("backanalyse", "Find the wall friction whose run-out matches a field value");
    back->add_option("config", baConfig, "Pipeline config")->required();
    back->add_option("--target-runout", ba.targetRunout, "Field run-out (m)")->check(CLI::PositiveNumber);
    back->add_option("--lower", ba.lower, "Lower friction of the bracket");
    back->add_option("--upper", ba.upper, "Upper friction of the bracket");
    back->add_option("--tolerance-m", ba.runoutTolerance, "Stop when the run-out is this close (m)");
    back->add_option("--max-runs", ba.maxRuns, "Most pipeline runs");
    back->add_option("--runout-field", ba.runoutField, "metrics.json field compared (path_runout_m or runout_m)");
    back->add_option("--set", ba.baseOverrides, "Override an option of every run: key.path=value");
    int baThreads = 0;
    back->add_option("--threads", baThreads,
                     "Threads per run, >= 1 (default: the config's with --jobs 1, else cores / jobs)");
    int baJobs = 0;
    back->add_option("--jobs", baJobs, "Pipeline runs at once, each a child process (default: " + std::to_string(kDefaultJobs) + "; under mpirun, per rank, default 1)")
        ->check(CLI::PositiveNumber);
    back->add_option("--batch", ba.batch,
                     "Friction values per round (the answer depends on it, never on --jobs; default 2)")
        ->check(CLI::PositiveNumber);

    rockslide::DiagnoseRequest dg;
    std::string dgConfig, dgObservation, dgOut;
    auto* diag = app.add_subcommand(
        "diagnose", "Where a simulation misses an observation, which unmodelled effect explains it, how far it closes the gap");
    diag->add_option("config", dgConfig, "Pipeline config (terrain.site .. analyse)")->required();
    diag->add_option("--observation", dgObservation, "Observation folder (docs/observation.md)")->required();
    diag->add_option("--out", dgOut, "Output folder (default: <output_dir>/diagnose-<observation folder name>)");
    diag->add_option("--jobs", dg.jobs, "Simulations at once (processes of one thread each; under mpirun, per rank, default its cores)")->check(CLI::PositiveNumber);
    diag->add_option("--seeds", dg.options.seeds, "Source seeds of the noise floor (>= 4)");
    diag->add_option("--confirmation-seeds", dg.options.confirmationSeeds, "Fresh seeds each fitted candidate runs with")
        ->check(CLI::PositiveNumber);
    diag->add_option("--set", dg.overrides, "Override an option of every run: key.path=value");

    rockslide::TwinRequest tw;
    std::string twConfig, twOut;
    auto* twin = app.add_subcommand("twin", "Make a synthetic observation with a withheld effect (the truth kept beside it)");
    twin->add_option("config", twConfig, "Pipeline config")->required();
    twin->add_option("--effect", tw.effect, "none, calibration, friction_zone, velocity_weakening, entrainment or terrain_change")
        ->required();
    twin->add_option("--seed", tw.seed, "Draws the effect's place and strength and the source packing")->required();
    twin->add_option("--out", twOut, "Observation folder to write (the truth goes to <out>.truth.json)")->required();
    twin->add_option("--set", tw.overrides, "Override an option: key.path=value");

    auto* bench = app.add_subcommand("bench", "Engine benchmarks");
    auto* avalanche = bench->add_subcommand("avalanche", "The peer benchmark scenario (docs/bench-scenario.md)");
    int benchThreads = 1;
    long benchSteps = 20000;
    std::string benchData = rockslide::dem::bench::defaultAvalancheData().string();
    avalanche->add_option("--threads", benchThreads, "OpenMP threads")->check(CLI::PositiveNumber);
    avalanche->add_option("--steps", benchSteps, "Steps (the peers run 20,000)")->check(CLI::PositiveNumber);
    avalanche->add_option("--data", benchData, "Folder with particles.txt and slope.stl");
    auto* wenjiagou = bench->add_subcommand(
        "wenjiagou", "A config's avalanche run (default the reduced Wenjiagou model): particles x steps / loop time");
    rockslide::WenjiagouBenchRequest wb;
    wb.config = ROCKSLIDE_SOURCE_DIR "/configs/reduced.yaml";
    wenjiagou->add_option("config", wb.config, "Pipeline config with a simulate stage")->capture_default_str();
    wenjiagou->add_option("--threads", wb.threads, "Threads of the run")->check(CLI::PositiveNumber)->capture_default_str();
    wenjiagou->add_option("--set", wb.overrides, "Override an option: key.path=value (repeatable)");
    wenjiagou->add_flag("--avalanche", wb.avalanche,
                        "Also run the engine benchmark's scenario (rockslide bench avalanche) on the same threads, and "
                        "print the ratio of the two rates");
    wenjiagou->add_option("--avalanche-steps", wb.avalancheSteps, "Its steps")->check(CLI::PositiveNumber)->capture_default_str();
    bench->require_subcommand(1);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    // A thread count, when given, is a positive number (0 or less would silently fall back to
    // the config's value).
    const std::pair<CLI::App*, int> threadCounts[] = {{run, req.threads}, {sweep, sweepThreads}, {back, baThreads}};
    for (const auto& [cmd, threads] : threadCounts) {
        if (cmd->parsed() && cmd->count("--threads") && threads < 1) {
            std::cerr << fmt::format("rockslide: --threads must be >= 1 (got {})\n", threads);
            return 2;
        }
    }
    // Under mpirun, the commands that fan out run on every rank: rank 0 runs the command and
    // hands out its pipeline runs, the other ranks serve them (ensemble/MpiSlots.hpp).
    std::optional<rockslide::mpi::Session> mpi;
    if ((sweep->parsed() || back->parsed() || diag->parsed()) && rockslide::mpi::launchedAsRank()) {
        mpi.emplace();
        if (mpi->rank() != 0) {
            const int jobs = sweep->parsed() ? sweepJobs : back->parsed() ? baJobs : diag->count("--jobs") ? dg.jobs : 0;
            return mpi->serve(jobs > 0 ? jobs : diag->parsed() ? usableCores() : 1);
        }
    }
    rockslide::mpi::Session* ranks = mpi ? &*mpi : nullptr;
    try {
        if (app.got_subcommand("stages")) {
            printStages(registry);
            return 0;
        }
        if (sweep->parsed()) {
            const auto result =
                rockslide::runTable4(sweepFile, registry, ensembleRun(sweepJobs, sweepThreads, ranks), sweepSets);
            std::cout << rockslide::table4Markdown(result);
            return 0;
        }
        if (back->parsed()) {
            const auto result = rockslide::runBackAnalysis(baConfig, registry, ba, ensembleRun(baJobs, baThreads, ranks));
            std::cout << result.markdown();
            return result.converged ? 0 : 3;
        }
        if (diag->parsed()) {
            if (ranks) dg.slots = ranks->slots(diag->count("--jobs") ? dg.jobs : usableCores());
            dg.config = dgConfig;
            dg.observation = dgObservation;
            std::filesystem::path obsName = std::filesystem::path(dgObservation).lexically_normal();
            if (obsName.filename().empty()) obsName = obsName.parent_path();  // "folder/"
            dg.outDir = dgOut.empty() ? loadConfig(dgConfig, registry, dg.overrides).outputDir /
                                            ("diagnose-" + obsName.filename().string())
                                      : std::filesystem::path(dgOut);
            const auto result = rockslide::runDiagnoseCommand(dg, registry);
            std::cout << result.markdown();
            std::cerr << fmt::format("rockslide: diagnosis in {} ({} simulations, {:.0f} s)\n", dg.outDir.string(),
                                     result.simulations, result.wallSeconds);
            return 0;
        }
        if (twin->parsed()) {
            tw.config = twConfig;
            tw.outDir = twOut;
            rockslide::runTwinCommand(tw, registry);
            std::cerr << fmt::format("rockslide: twin observation in {}; truth in {}.truth.json\n", twOut, twOut);
            return 0;
        }
        if (avalanche->parsed()) {
            const auto r = rockslide::dem::bench::runAvalanche(benchData, benchThreads, benchSteps);
            std::cout << fmt::format("particles={} steps={} loop_time_s={:.3f} Z={:.3f} bytes_per_particle={:.0f}\n",
                                     r.particles, r.steps, r.loopSeconds, r.coordinationNumber, r.bytesPerParticle);
            std::cout << fmt::format("omp_wait_policy={} gomp_spincount={}\n", std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "default",
                    std::getenv("GOMP_SPINCOUNT") ? std::getenv("GOMP_SPINCOUNT") : "default");
            std::cout << fmt::format("mean_downslope_velocity_m_s={:.3f} (peers at step 20000: 31.2)\n",
                                     r.meanDownslopeVelocity);
            std::cout << fmt::format("avalanche-bench threads={} particle_steps_per_s={:.4g}\n", r.threads,
                                     r.particleStepsPerSecond);
            return 0;
        }
        if (wenjiagou->parsed()) {
            wb.avalancheData = benchData;
            return rockslide::runWenjiagouBench(registry, wb);
        }
        if (app.got_subcommand("run")) {
            req.configFile = config;
            return runCommand(registry, req);
        }
    } catch (const ConfigError& e) {
        std::cerr << "rockslide: config error: " << e.what() << "\n";
        return 2;
    } catch (const StageError& e) {
        // An option that a stage found wrong only while running is still a config error.
        std::cerr << "rockslide: " << (e.isConfigError() ? "config error: " : "error: ") << e.what() << "\n";
        return e.isConfigError() ? 2 : 1;
    } catch (const std::exception& e) {
        std::cerr << "rockslide: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
