#include "pipeline/Runner.hpp"

#include <cstdlib>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/FileDigest.hpp"
#include "pipeline/Hash.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/ProcessTag.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/StageContext.hpp"
#include "pipeline/StageError.hpp"
#include "pipeline/StageLock.hpp"

namespace rockslide {
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "stage.json";
constexpr const char* kTmpMark = ".tmp-";    // .stages/<stage>-<key12>.tmp-<host>-<pid>
constexpr const char* kLinkMark = ".link-";  // <run>/.<stage>.link-<host>-<pid>

std::string shortKey(const std::string& key) { return key.substr(0, 12); }

fs::path keyedDir(const fs::path& outDir, const std::string& stage, const std::string& key) {
    return outDir / ".stages" / (stage + "-" + shortKey(key));
}

// Why the keyed folder does not hold a complete output of `key` ("" when it does): no
// manifest, a manifest of another key, or an output file deleted, truncated or edited since
// the manifest recorded it.
std::string staleReason(const fs::path& dir, const std::string& key) {
    const fs::path m = dir / kManifest;
    if (!fs::exists(m)) return "no output yet";
    json j;
    try {
        j = json::parse(readFile(m));
    } catch (const std::exception& e) {
        return m.string() + " cannot be read (" + e.what() + ")";
    }
    if (j.value("stage_key", "") != key) return m.string() + " is of another key";
    if (j.contains("files") && j["files"].is_object())
        for (const auto& [file, recorded] : j["files"].items()) {
            const std::string why = digestMismatch(dir / file, recorded);
            if (!why.empty()) return why;
        }
    return "";
}

bool isComplete(const fs::path& dir, const std::string& key) { return staleReason(dir, key).empty(); }

// Points <run>/<stage> at the keyed folder, replacing an old link atomically.
void linkInto(const fs::path& runDir, const std::string& stage, const fs::path& target) {
    fs::create_directories(runDir);
    const fs::path link = runDir / stage;
    const fs::path tmp = runDir / ("." + stage + kLinkMark + processTag());
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::create_directory_symlink(fs::relative(target, runDir), tmp);
    if (fs::exists(fs::symlink_status(link)) && !fs::is_symlink(fs::symlink_status(link)))
        fs::remove_all(link);
    fs::rename(tmp, link);
}

// Removes what killed runs on this host left: temporary stage folders in .stages/ and
// temporary links in the run folder whose process is gone. Folders of live
// processes and of other hosts are left alone; so is every ".scratch" folder (a stage's
// resume checkpoint, removed when that stage completes).
void removeDeadTemporaries(const fs::path& outDir, const fs::path& runDir) {
    std::error_code ec;
    const std::pair<fs::path, std::string> places[] = {{outDir / ".stages", kTmpMark}, {runDir, kLinkMark}};
    for (const auto& [folder, mark] : places) {
        if (!fs::is_directory(folder, ec)) continue;
        for (const auto& entry : fs::directory_iterator(folder, ec)) {
            const std::string name = entry.path().filename().string();
            const auto at = name.rfind(mark);
            if (at == std::string::npos || !isDeadLocalProcess(name.substr(at + mark.size()))) continue;
            log::info("removing {}, left by a killed run", entry.path().string());
            fs::remove_all(entry.path(), ec);
        }
    }
}

// After a run, every link in <run>/ is an output of this config: a stage linked by this run,
// or one of this config's stages whose link already points at its complete output of this
// config's key. Any other link (a stage after a failure, a later stage of --only whose input
// changed, a stage no longer in the config) would show an output made from other inputs: it
// is removed. The outputs themselves stay in .stages/ and are found again by a run of the
// config that made them.
void removeForeignLinks(const fs::path& runDir, const Registry& registry, const ResolvedConfig& config,
                        const std::map<std::string, std::string>& keyOf, const std::set<std::string>& linked) {
    std::error_code ec;
    if (!fs::is_directory(runDir, ec)) return;
    for (const auto& entry : fs::directory_iterator(runDir, ec)) {
        const std::string stage = entry.path().filename().string();
        if (!fs::is_symlink(entry.symlink_status()) || !registry.find(stage) || linked.count(stage)) continue;
        const auto key = keyOf.find(stage);
        if (key != keyOf.end()) {
            const fs::path own = keyedDir(config.outputDir, stage, key->second);
            if (fs::read_symlink(entry.path(), ec).filename() == own.filename() && isComplete(own, key->second))
                continue;
        }
        log::info("[{}] unlinked from {}: not an output of this config", stage, runDir.string());
        fs::remove(entry.path(), ec);
    }
}

}  // namespace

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

    const std::pair<const char*, std::string> named[] = {{"--from", request.from}, {"--only", request.only}};
    for (const auto& [option, name] : named)
        if (!name.empty() && !keyOf.count(name)) {
            std::string listed;
            for (const auto& s : config.stages) listed += (listed.empty() ? "" : ", ") + s;
            throw ConfigError(option, "stages", "stage '" + name + "' is not in this config's stage list",
                              "use one of: " + listed);
        }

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
    removeDeadTemporaries(config.outputDir, report.runDir);
    bool forcing = false;
    json runLog = {{"config_file", config.file.string()}, {"config_hash", config.hash},
                   {"code_version", codeVersionString()}, {"threads", threads},
                   {"started_utc", utcNowIso8601()}, {"host", hostName()}, {"config", config.resolved},
                   {"stages", json::array()}};
    // A run started by a rank of an mpirun ensemble (ensemble/MpiSlots.hpp) says which.
    if (const char* rank = std::getenv("ROCKSLIDE_MPI_RANK")) runLog["mpi_rank"] = std::atoi(rank);
    auto writeRunLog = [&]() { writeFileAtomic(report.runDir / "run.json", runLog.dump(2) + "\n"); };
    std::set<std::string> linked;
    auto link = [&](const std::string& name, const fs::path& dir) {
        linkInto(report.runDir, name, dir);
        linked.insert(name);
    };
    auto removeForeign = [&](std::vector<std::string>& also) {
        try {
            removeForeignLinks(report.runDir, m_registry, config, keyOf, linked);
        } catch (const std::exception& e) {
            also.push_back(std::string("stale links not removed: ") + e.what());
        }
    };

    try {
        bool pastOnly = false;  // stages after the --only one (config order is topological): not its inputs
        for (const auto& name : config.stages) {
            const std::string& key = keyOf.at(name);
            const fs::path dir = keyedDir(config.outputDir, name, key);
            const fs::path scratch = dir.string() + ".scratch";
            if (name == request.from) forcing = true;
            const bool selected = request.only.empty() || request.only == name;
            const bool force = request.force || forcing || (!request.only.empty() && request.only == name);
            if (!selected && pastOnly) {
                if (isComplete(dir, key)) link(name, dir);
                report.stages.push_back({name, key, StageOutcome::Status::Skipped, 0.0, dir});
                continue;
            }
            if (!request.only.empty() && request.only == name) pastOnly = true;
            if (!selected) {
                if (!isComplete(dir, key))
                    throw Error(fmt::format("--only {}: its input stage {} has no up-to-date output; run without --only first",
                                            request.only, name));
                link(name, dir);
                report.stages.push_back({name, key, StageOutcome::Status::Skipped, 0.0, dir});
                continue;
            }
            if (!force) {
                const std::string why = staleReason(dir, key);
                if (why.empty()) {
                    log::info("[{}] up to date ({})", name, shortKey(key));
                    link(name, dir);
                    // A checkpoint left beside a complete output (a kill after the rename) is spent.
                    std::error_code ec;
                    fs::remove_all(scratch, ec);
                    report.stages.push_back({name, key, StageOutcome::Status::UpToDate, 0.0, dir});
                    runLog["stages"].push_back({{"stage", name}, {"key", key}, {"status", "up to date"}});
                    continue;
                }
                if (fs::exists(dir / kManifest)) log::info("[{}] {}: running it again", name, why);
            }

            // One process computes a key; others that need it (a --jobs sweep, another machine
            // on the output folder) wait for it and link it (pipeline/StageLock.hpp). The lock
            // lies beside the keyed folder, in .stages/, which a fresh output folder lacks.
            fs::create_directories(dir.parent_path());
            const std::unique_ptr<StageLock> lock = StageLock::acquire(
                dir.string() + ".lock", [&] { return !force && isComplete(dir, key); }, {},
                [&](const json& holder) {
                    log::info("[{}] waiting: {} ({}) is computing it", name, holder.value("host", "?"),
                              holder.value("pid", 0L));
                },
                [&](const json& stale, const std::string& why) {
                    log::info("[{}] taking over the lock of {} ({}): {}", name, stale.value("host", "?"),
                              stale.value("pid", 0L), why);
                });
            if (!lock) {
                log::info("[{}] made by another process ({})", name, shortKey(key));
                link(name, dir);
                report.stages.push_back({name, key, StageOutcome::Status::UpToDate, 0.0, dir});
                runLog["stages"].push_back(
                    {{"stage", name}, {"key", key}, {"status", "up to date"}, {"made_by", "another process"}});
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

            const fs::path tmp = dir.string() + kTmpMark + processTag();
            double seconds = 0;
            try {
                fs::remove_all(tmp);
                fs::create_directories(tmp);
                fs::create_directories(scratch);
                log::info("[{}] running ({})", name, shortKey(key));
                const auto t0 = std::chrono::steady_clock::now();
                StageContext ctx(opts, tmp, inputDirs, scratch, prov, threads);
                stage.run(ctx);
                seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                json files = json::object();
                for (const auto& entry : fs::recursive_directory_iterator(tmp))
                    if (entry.is_regular_file())
                        files[fs::relative(entry.path(), tmp).string()] = fileDigest(entry.path());
                json manifest = {{"stage", name},         {"stage_key", key},
                                 {"options", opts.json()}, {"provenance", prov.toJson()},
                                 {"summary", ctx.summary()}, {"seconds", seconds},
                                 {"threads", threads},     {"files", files},
                                 {"made_by", processTag()}};
                writeFileAtomic(tmp / kManifest, manifest.dump(2) + "\n");
                std::error_code ec;
                if (lock->lost() && !force && isComplete(dir, key)) {
                    // Presumed dead while computing, another process made and installed the
                    // same key meanwhile: its output stays (the same bytes), ours goes.
                    log::warn("[{}] lock lost while computing; keeping the output another process installed", name);
                    fs::remove_all(tmp, ec);
                } else {
                    // Replace the keyed folder: an incomplete one (no manifest) may be left from a crash.
                    fs::remove_all(dir, ec);
                    fs::rename(tmp, dir);
                }
                fs::remove_all(scratch, ec);
                link(name, dir);
            } catch (const std::exception& e) {
                // The first error is the run's error; what fails while recording it is added.
                const std::string first = e.what();
                std::vector<std::string> also;
                std::error_code ec;
                fs::remove_all(tmp, ec);
                runLog["stages"].push_back({{"stage", name}, {"key", key}, {"status", "failed"}, {"error", first}});
                runLog["failed"] = {{"stage", name}, {"error", first}, {"provenance", prov.toJson()}};
                try {
                    writeRunLog();
                } catch (const std::exception& e2) {
                    also.push_back(std::string("run.json not written: ") + e2.what());
                }
                removeForeign(also);
                throw StageError(name, std::current_exception(), also);
            }
            log::info("[{}] done in {:.1f} s", name, seconds);
            report.stages.push_back({name, key, StageOutcome::Status::Ran, seconds, dir});
            runLog["stages"].push_back({{"stage", name}, {"key", key}, {"status", "ran"}, {"seconds", seconds}});
            writeRunLog();
        }
    } catch (const StageError&) {
        throw;
    } catch (const std::exception&) {
        std::vector<std::string> also;
        removeForeign(also);
        throw;
    }
    std::vector<std::string> also;
    removeForeign(also);
    for (const auto& a : also) log::warn("{}", a);  // every stage ran: a warning, not a failed run
    runLog["finished_utc"] = utcNowIso8601();
    writeRunLog();
    return report;
}

}  // namespace rockslide
