#pragma once
// Declared options of a stage: type, unit, range or choices, default and help, in one place
// (after GDAL's AddArg). The runner validates every stage's section against these before any
// stage runs.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rockslide {

enum class OptionType {
    Bool,
    Integer,
    Number,      // a double; may carry a unit
    String,
    Path,        // a file path, resolved relative to the config file's folder
    NumberList,  // a list of doubles; may carry a unit
    StringList,
    PathList,    // a list of file paths, each resolved like Path
    Json,        // a structured value checked by a custom check
};

std::string optionTypeName(OptionType type);

class OptionSpec {
public:
    OptionSpec(std::string key, OptionType type, std::string help);

    OptionSpec& unit(std::string u);  // SI symbol: "m", "s", "Pa", "N/m", "kg/m^3", "deg", "1"
    OptionSpec& defaultValue(nlohmann::json v);
    OptionSpec& required();
    OptionSpec& min(double v, bool exclusive = false);
    OptionSpec& max(double v, bool exclusive = false);
    OptionSpec& choices(std::vector<std::string> c);
    OptionSpec& listSize(std::size_t minSize, std::size_t maxSize);
    OptionSpec& mustExist();  // Path, PathList: the file(s) must exist
    OptionSpec& nullable();   // null is a valid value (e.g. "no observation given")
    // Extra check for Json options (and any other): return an error message or "".
    OptionSpec& check(std::function<std::string(const nlohmann::json&)> fn);

    const std::string& key() const { return m_key; }
    OptionType type() const { return m_type; }
    const std::string& help() const { return m_help; }
    const std::string& unitSymbol() const { return m_unit; }
    const std::optional<nlohmann::json>& defaultJson() const { return m_default; }
    bool isRequired() const { return m_required; }
    bool isNullable() const { return m_nullable; }
    bool pathMustExist() const { return m_mustExist; }
    const std::vector<std::string>& choiceList() const { return m_choices; }

    // Checks `value` and returns it normalised (a unit suffix such as "5 s" stripped, a Path made
    // absolute against `baseDir`); on a bad value returns an error message in `error`.
    nlohmann::json normalise(const nlohmann::json& value, const std::string& baseDir,
                             std::string& error, std::string& fix) const;

    std::string describe() const;  // one line for `rockslide stages`

private:
    std::string checkRange(double v) const;

    std::string m_key;
    OptionType m_type;
    std::string m_help;
    std::string m_unit;
    std::optional<nlohmann::json> m_default;
    bool m_required = false;
    bool m_nullable = false;
    bool m_mustExist = false;
    std::optional<double> m_min, m_max;
    bool m_minExclusive = false, m_maxExclusive = false;
    std::vector<std::string> m_choices;
    std::size_t m_minSize = 0, m_maxSize = static_cast<std::size_t>(-1);
    std::function<std::string(const nlohmann::json&)> m_check;
};

// The declared options of one stage, in declaration order.
class OptionSet {
public:
    OptionSpec& add(std::string key, OptionType type, std::string help);
    const std::vector<OptionSpec>& specs() const { return m_specs; }
    const OptionSpec* find(const std::string& key) const;

private:
    std::vector<OptionSpec> m_specs;
};

}  // namespace rockslide
