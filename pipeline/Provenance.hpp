#pragma once
// What produced an output: recorded in every file a stage writes (HDF5 attributes, GeoTIFF
// metadata, PNG text chunks, a "provenance" object in JSON) and in the stage manifest.
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace rockslide {

struct Provenance {
    std::string stage;          // "terrain.mesh"
    std::string stageKey;       // sha256 of everything the outputs depend on
    std::string configHash;     // sha256 of the whole resolved config
    std::string configFile;     // absolute path of the config
    std::string codeVersion;    // "rockslide 0.1.0 (git abc123)"
    std::map<std::string, std::string> inputs;  // upstream stage -> its key; external file -> sha256
    std::string createdUtc;     // ISO 8601

    // Flat key/value pairs, prefixed "rockslide_": for formats that hold string metadata.
    std::map<std::string, std::string> attributes() const;
    nlohmann::json toJson() const;
    static Provenance fromJson(const nlohmann::json& j);
};

std::string codeVersionString();  // "rockslide 0.1.0 (git abc123)"
std::string projectVersion();     // "0.1.0"
std::string utcNowIso8601();

}  // namespace rockslide
