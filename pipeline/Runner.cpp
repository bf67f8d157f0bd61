#include "pipeline/Runner.hpp"

#include <unistd.h>

#include <chrono>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hash.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/StageContext.hpp"

namespace rockslide {
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "stage.json";

std::string shortKey(const std::string& key) { return key.substr(0, 12); }

fs::path keyedDir(const fs::path& outDir, const std::string& stage, const std::string& key) {
    return outDir / ".stages" / (stage + "-" + shortKey(key));
}

bool isComplete(const fs::path& dir, const std::string& key) {
    const fs::path m = dir / kManifest;
    if (!fs::exists(m)) return false;
    try {
        const json j = json::parse(readFile(m));
        return j.value("stage_key", "") == key;
    } catch (const std::exception&) {
        return false;
    }
}

// Points <run>/<stage> at the keyed folder, replacing an old link atomically.
void linkInto(const fs::path& runDir, const std::string& stage, const fs::path& target) {
    fs::create_directories(runDir);
    const fs::path link = runDir / stage;
    const fs::path tmp = runDir / ("." + stage + ".link-" + std::to_string(::getpid()));
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::create_directory_symlink(fs::relative(target, runDir), tmp);
    if (fs::exists(fs::symlink_status(link)) && !fs::is_symlink(fs::symlink_status(link)))
        fs::remove_all(link);
    fs::rename(tmp, link);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> Runner::keys(const ResolvedConfig& config) const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& k : computeKeys(config)) out.emplace_back(k.stage, k.key);
    return out;
}

std::vector<Runner::StageKey> Runner::computeKeys(const ResolvedConfig& config) const {
    std::vector<StageKey> out;
    std::map<std::string, std::string> byName;
    for (const auto& name : config.stages) {
        const Stage& stage = m_registry.get(name);
        const Options& opts = config.options.at(name);
        json k = {{"stage", name},
                  {"stage_version", stage.version()},
                  {"code_version", projectVersion()},
                  {"options", opts.json()}};
        json inputs = json::object();
        for (const auto& in : stage.inputs(opts)) inputs[in] = byName.at(in);
        k["inputs"] = inputs;
        std::map<std::string, std::string> files;
        for (const auto& f : stage.externalFiles(opts)) files[f.string()] = sha256File(f);
        k["external_files"] = files;
        const std::string key = sha256Hex(k.dump());
        byName[name] = key;
        out.push_back({name, key, files});
    }
    return out;
}

RunReport Runner::run(const RunRequest& request) const {
    return run(loadConfig(request.configFile, m_registry, request.overrides), request);
}

RunReport Runner::run(const ResolvedConfig& config, const RunRequest& request) const {
    RunReport report;
    report.config = config;
    report.runDir = config.outputDir / config.runName;
    const auto keyList = computeKeys(config);
    std::map<std::string, std::string> keyOf;
    std::map<std::string, std::map<std::string, std::string>> externalOf;
    for (const auto& k : keyList) {
        keyOf[k.stage] = k.key;
        externalOf[k.stage] = k.externalFiles;
    }

    for (const auto& name : {request.from, request.only})
        if (!name.empty() && !keyOf.count(name))
            throw ConfigError(config.file.string(), "stages",
                              "stage '" + name + "' is not in this config's stage list", "");

    if (request.validateOnly) {
        for (const auto& [name, key, files] : keyList) {
            const fs::path dir = keyedDir(config.outputDir, name, key);
            report.stages.push_back({name, key, isComplete(dir, key) ? StageOutcome::Status::UpToDate
                                                                      : StageOutcome::Status::Skipped,
                                     0.0, dir});
        }
        return report;
    }

    int threads = request.threads > 0 ? request.threads : config.threads;
    if (threads <= 0) threads = std::max(1u, std::thread::hardware_concurrency());

    fs::create_directories(report.runDir);
    bool forcing = false;
    json runLog = {{"config_file", config.file.string()}, {"config_hash", config.hash},
                   {"code_version", codeVersionString()}, {"threads", threads},
                   {"started_utc", utcNowIso8601()}, {"config", config.resolved}, {"stages", json::array()}};
    auto writeRunLog = [&]() { writeFileAtomic(report.runDir / "run.json", runLog.dump(2) + "\n"); };

    bool pastOnly = false;  // stages after the --only one (config order is topological): not its inputs
    for (const auto& name : config.stages) {
        const std::string& key = keyOf.at(name);
        const fs::path dir = keyedDir(config.outputDir, name, key);
        if (name == request.from) forcing = true;
        const bool selected = request.only.empty() || request.only == name;
        const bool force = request.force || forcing || (!request.only.empty() && request.only == name);
        if (!selected && pastOnly) {
            if (isComplete(dir, key)) linkInto(report.runDir, name, dir);
            report.stages.push_back({name, key, StageOutcome::Status::Skipped, 0.0, dir});
            continue;
        }
        if (!request.only.empty() && request.only == name) pastOnly = true;
        if (!selected) {
            if (!isComplete(dir, key))
                throw Error(fmt::format("--only {}: its input stage {} has no up-to-date output; run without --only first",
                                        request.only, name));
            linkInto(report.runDir, name, dir);
            report.stages.push_back({name, key, StageOutcome::Status::Skipped, 0.0, dir});
            continue;
        }
        if (!force && isComplete(dir, key)) {
            log::info("[{}] up to date ({})", name, shortKey(key));
            linkInto(report.runDir, name, dir);
            report.stages.push_back({name, key, StageOutcome::Status::UpToDate, 0.0, dir});
            runLog["stages"].push_back({{"stage", name}, {"key", key}, {"status", "up to date"}});
            continue;
        }

        const Stage& stage = m_registry.get(name);
        const Options& opts = config.options.at(name);
        Provenance prov;
        prov.stage = name;
        prov.stageKey = key;
        prov.configHash = config.hash;
        prov.configFile = config.file.string();
        prov.codeVersion = codeVersionString();
        prov.createdUtc = utcNowIso8601();
        std::map<std::string, fs::path> inputDirs;
        for (const auto& in : stage.inputs(opts)) {
            prov.inputs[in] = keyOf.at(in);
            inputDirs[in] = keyedDir(config.outputDir, in, keyOf.at(in));
        }
        for (const auto& [file, hash] : externalOf.at(name)) prov.inputs[file] = hash;

        const fs::path tmp = dir.string() + ".tmp-" + std::to_string(::getpid());
        const fs::path scratch = dir.string() + ".scratch";
        fs::remove_all(tmp);
        fs::create_directories(tmp);
        fs::create_directories(scratch);
        log::info("[{}] running ({})", name, shortKey(key));
        const auto t0 = std::chrono::steady_clock::now();
        StageContext ctx(opts, tmp, inputDirs, scratch, prov, threads);
        try {
            stage.run(ctx);
        } catch (const std::exception& e) {
            std::error_code ec;
            fs::remove_all(tmp, ec);
            runLog["stages"].push_back({{"stage", name}, {"key", key}, {"status", "failed"}, {"error", e.what()}});
            runLog["failed"] = {{"stage", name}, {"error", e.what()}, {"provenance", prov.toJson()}};
            writeRunLog();
            throw;
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        json files = json::object();
        for (const auto& entry : fs::recursive_directory_iterator(tmp))
            if (entry.is_regular_file())
                files[fs::relative(entry.path(), tmp).string()] = entry.file_size();
        json manifest = {{"stage", name},         {"stage_key", key},
                         {"options", opts.json()}, {"provenance", prov.toJson()},
                         {"summary", ctx.summary()}, {"seconds", seconds},
                         {"threads", threads},     {"files", files}};
        writeFileAtomic(tmp / kManifest, manifest.dump(2) + "\n");
        // Replace the keyed folder: an incomplete one (no manifest) may be left from a crash.
        std::error_code ec;
        fs::remove_all(dir, ec);
        fs::rename(tmp, dir);
        fs::remove_all(scratch, ec);
        linkInto(report.runDir, name, dir);
        log::info("[{}] done in {:.1f} s", name, seconds);
        report.stages.push_back({name, key, StageOutcome::Status::Ran, seconds, dir});
        runLog["stages"].push_back({{"stage", name}, {"key", key}, {"status", "ran"}, {"seconds", seconds}});
        writeRunLog();
    }
    runLog["finished_utc"] = utcNowIso8601();
    writeRunLog();
    return report;
}

}  // namespace rockslide
