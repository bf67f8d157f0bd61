#include "pipeline/Provenance.hpp"

#include <chrono>
#include <ctime>

#include <fmt/format.h>

#include "pipeline/Version.hpp"

namespace rockslide {

std::string projectVersion() { return ROCKSLIDE_VERSION; }

std::string codeVersionString() {
    return fmt::format("rockslide {} (git {})", ROCKSLIDE_VERSION, ROCKSLIDE_GIT_COMMIT);
}

std::string utcNowIso8601() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

std::map<std::string, std::string> Provenance::attributes() const {
    std::map<std::string, std::string> a{
        {"rockslide_stage", stage},           {"rockslide_stage_key", stageKey},
        {"rockslide_config_hash", configHash}, {"rockslide_config_file", configFile},
        {"rockslide_code_version", codeVersion}, {"rockslide_created_utc", createdUtc}};
    std::string in;
    for (const auto& [k, v] : inputs) in += (in.empty() ? "" : ";") + k + "=" + v;
    a["rockslide_inputs"] = in;
    return a;
}

nlohmann::json Provenance::toJson() const {
    return {{"stage", stage},           {"stage_key", stageKey},     {"config_hash", configHash},
            {"config_file", configFile}, {"code_version", codeVersion}, {"inputs", inputs},
            {"created_utc", createdUtc}};
}

Provenance Provenance::fromJson(const nlohmann::json& j) {
    Provenance p;
    p.stage = j.value("stage", "");
    p.stageKey = j.value("stage_key", "");
    p.configHash = j.value("config_hash", "");
    p.configFile = j.value("config_file", "");
    p.codeVersion = j.value("code_version", "");
    p.createdUtc = j.value("created_utc", "");
    if (j.contains("inputs")) p.inputs = j["inputs"].get<std::map<std::string, std::string>>();
    return p;
}

}  // namespace rockslide
