// The rockslide command line: run a pipeline config, list stages and their options.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "pipeline/Provenance.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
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
    run->add_option("--threads", req.threads, "Threads (default: the config's, 0 = all cores)");

    app.add_subcommand("stages", "List every stage and its options with units and help");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (app.got_subcommand("stages")) {
            printStages(registry);
            return 0;
        }
        if (app.got_subcommand("run")) {
            req.configFile = config;
            return runCommand(registry, req);
        }
    } catch (const ConfigError& e) {
        std::cerr << "rockslide: config error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "rockslide: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
