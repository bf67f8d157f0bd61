#pragma once
// Make-style runner. Each stage's key is the sha256 of its name, version, the code version, its
// resolved options, its inputs' keys and the content of the external files it reads. Outputs of
// a key live in <output_dir>/.stages/<stage>-<key12>/ (built in a temporary folder and renamed
// into place, then a manifest stage.json written last); <output_dir>/<run>/<stage> links to the
// current one. A stage whose keyed folder is complete is not run again; runs that share a stage
// with equal key (a sweep) share its outputs.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/Config.hpp"

namespace rockslide {

class Registry;

struct RunRequest {
    std::filesystem::path configFile;
    std::vector<std::string> overrides;  // --set key=value
    bool validateOnly = false;
    std::string from;  // run this stage and everything after it, stale or not
    std::string only;  // run just this stage (its inputs must exist)
    bool force = false;
    int threads = 0;   // 0: the config's value
};

struct StageOutcome {
    std::string stage, key;
    enum class Status { UpToDate, Ran, Skipped } status;
    double seconds = 0;
    std::filesystem::path dir;
};

struct RunReport {
    ResolvedConfig config;
    std::vector<StageOutcome> stages;
    std::filesystem::path runDir;
};

class Runner {
public:
    explicit Runner(const Registry& registry) : m_registry(registry) {}
    RunReport run(const RunRequest& request) const;
    // Runs an already-resolved config (the sweep and the back-analysis build configs in code).
    RunReport run(const ResolvedConfig& config, const RunRequest& request) const;
    // Key of each stage of a resolved config, without running anything.
    std::vector<std::pair<std::string, std::string>> keys(const ResolvedConfig& config) const;

private:
    struct StageKey {
        std::string stage, key;
        std::map<std::string, std::string> externalFiles;  // path -> sha256, hashed once per run
    };
    std::vector<StageKey> computeKeys(const ResolvedConfig& config) const;

    const Registry& m_registry;
};

}  // namespace rockslide
