#pragma once
// The resolved, validated options of one stage: every declared key has a value (given or
// default) of the declared type, so accessors never guess.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rockslide {

class Options {
public:
    Options() = default;
    Options(std::string section, nlohmann::json values);

    const std::string& section() const { return m_section; }  // e.g. "terrain.mesh"
    const nlohmann::json& json() const { return m_values; }   // canonical, hashed into the key

    bool has(const std::string& key) const;
    bool isNull(const std::string& key) const;
    bool flag(const std::string& key) const;
    std::int64_t integer(const std::string& key) const;
    double number(const std::string& key) const;
    std::string string(const std::string& key) const;
    std::string path(const std::string& key) const;  // absolute
    std::vector<double> numbers(const std::string& key) const;
    std::vector<std::string> strings(const std::string& key) const;
    const nlohmann::json& raw(const std::string& key) const;

private:
    const nlohmann::json& at(const std::string& key) const;
    std::string m_section;
    nlohmann::json m_values = nlohmann::json::object();
};

}  // namespace rockslide
