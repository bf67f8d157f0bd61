#pragma once
// A pipeline config: YAML with a few top-level keys (run, output_dir, threads, stages) and one
// section per stage at the stage's dotted path. Loading validates everything against the
// registry's option specs and raises the first problem as a ConfigError naming file and key.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/Options.hpp"

namespace rockslide {

class Registry;

struct ResolvedConfig {
    std::filesystem::path file;         // absolute
    std::string runName;                // outputs/<run>/
    std::filesystem::path outputDir;    // absolute
    int threads = 1;
    std::vector<std::string> stages;    // in execution order
    std::map<std::string, Options> options;  // per stage, fully resolved
    nlohmann::json resolved;            // the effective config, written beside the results
    std::string hash;                   // sha256 of `resolved` (canonical dump)
};

// `overrides` are "key.path=value" strings (the value parsed as YAML).
ResolvedConfig loadConfig(const std::filesystem::path& file, const Registry& registry,
                          const std::vector<std::string>& overrides = {});
// Same from YAML text (tests); `baseDir` resolves relative paths, `name` is used in messages.
ResolvedConfig loadConfigText(const std::string& yamlText, const std::string& name,
                              const std::filesystem::path& baseDir, const Registry& registry,
                              const std::vector<std::string>& overrides = {});

}  // namespace rockslide
