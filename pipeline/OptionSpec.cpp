#include "pipeline/OptionSpec.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

namespace rockslide {
using nlohmann::json;

std::string optionTypeName(OptionType type) {
    switch (type) {
        case OptionType::Bool: return "bool";
        case OptionType::Integer: return "integer";
        case OptionType::Number: return "number";
        case OptionType::String: return "string";
        case OptionType::Path: return "path";
        case OptionType::NumberList: return "list of numbers";
        case OptionType::StringList: return "list of strings";
        case OptionType::PathList: return "list of paths";
        case OptionType::Json: return "structured value";
    }
    return "?";
}

OptionSpec::OptionSpec(std::string key, OptionType type, std::string help)
    : m_key(std::move(key)), m_type(type), m_help(std::move(help)) {}

OptionSpec& OptionSpec::unit(std::string u) { m_unit = std::move(u); return *this; }
OptionSpec& OptionSpec::defaultValue(json v) { m_default = std::move(v); return *this; }
OptionSpec& OptionSpec::required() { m_required = true; return *this; }
OptionSpec& OptionSpec::min(double v, bool exclusive) { m_min = v; m_minExclusive = exclusive; return *this; }
OptionSpec& OptionSpec::max(double v, bool exclusive) { m_max = v; m_maxExclusive = exclusive; return *this; }
OptionSpec& OptionSpec::choices(std::vector<std::string> c) { m_choices = std::move(c); return *this; }
OptionSpec& OptionSpec::listSize(std::size_t lo, std::size_t hi) { m_minSize = lo; m_maxSize = hi; return *this; }
OptionSpec& OptionSpec::mustExist() { m_mustExist = true; return *this; }
OptionSpec& OptionSpec::nullable() { m_nullable = true; return *this; }
OptionSpec& OptionSpec::check(std::function<std::string(const json&)> fn) { m_check = std::move(fn); return *this; }

std::string OptionSpec::checkRange(double v) const {
    if (!std::isfinite(v)) return "is not a finite number (NaN or infinity)";
    if (m_min && (m_minExclusive ? v <= *m_min : v < *m_min))
        return fmt::format("{} is below the allowed range (must be {} {})", v, m_minExclusive ? ">" : ">=", *m_min);
    if (m_max && (m_maxExclusive ? v >= *m_max : v > *m_max))
        return fmt::format("{} is above the allowed range (must be {} {})", v, m_maxExclusive ? "<" : "<=", *m_max);
    return "";
}

namespace {
// Accepts 5, "5", "5 s" (when the unit matches). Returns false with a message otherwise.
bool parseNumber(const json& v, const std::string& unit, double& out, std::string& error, std::string& fix) {
    if (v.is_number()) {
        out = v.get<double>();
        return true;
    }
    if (v.is_string()) {
        const std::string s = v.get<std::string>();
        std::istringstream in(s);
        double x;
        if (in >> x) {
            std::string rest;
            std::getline(in, rest);
            const auto b = rest.find_first_not_of(" \t");
            rest = b == std::string::npos ? "" : rest.substr(b);
            if (rest.empty()) {
                out = x;
                return true;
            }
            if (!unit.empty() && rest == unit) {
                out = x;
                return true;
            }
            error = unit.empty() ? fmt::format("'{}' carries a unit '{}' but this option has none", s, rest)
                                 : fmt::format("'{}' is in '{}' but this option is in '{}'", s, rest, unit);
            fix = unit.empty() ? "give a plain number" : fmt::format("convert to {} and give a plain number", unit);
            return false;
        }
        if (s == "nan" || s == "NaN" || s == ".nan") {
            error = "is NaN";
            fix = "give a finite number";
            return false;
        }
    }
    error = fmt::format("expected a number{}, got {}", unit.empty() ? "" : " in " + unit, v.dump());
    fix = "give a plain number";
    return false;
}
}  // namespace

json OptionSpec::normalise(const json& value, const std::string& baseDir, std::string& error,
                           std::string& fix) const {
    error.clear();
    fix.clear();
    if (value.is_null()) {
        if (m_nullable) return value;
        error = "must not be empty (null)";
        fix = m_default ? "remove the key to use the default " + m_default->dump() : "give a value";
        return value;
    }
    switch (m_type) {
        case OptionType::Bool:
            if (!value.is_boolean()) {
                error = fmt::format("expected true or false, got {}", value.dump());
                fix = "write true or false";
                return value;
            }
            break;
        case OptionType::Integer: {
            double x = 0;
            if (!parseNumber(value, m_unit, x, error, fix)) return value;
            if (std::floor(x) != x) {
                error = fmt::format("expected a whole number, got {}", x);
                fix = "give an integer";
                return value;
            }
            error = checkRange(x);
            if (!error.empty()) return value;
            return json(static_cast<std::int64_t>(x));
        }
        case OptionType::Number: {
            double x = 0;
            if (!parseNumber(value, m_unit, x, error, fix)) return value;
            error = checkRange(x);
            if (!error.empty()) {
                fix = "choose a value in the allowed range";
                return value;
            }
            if (m_check) error = m_check(json(x));
            return json(x);
        }
        case OptionType::String:
            if (!value.is_string()) {
                error = fmt::format("expected a string, got {}", value.dump());
                return value;
            }
            if (!m_choices.empty()) {
                const auto s = value.get<std::string>();
                bool found = false;
                for (const auto& c : m_choices) found = found || c == s;
                if (!found) {
                    std::string list;
                    for (const auto& c : m_choices) list += (list.empty() ? "" : ", ") + c;
                    error = fmt::format("'{}' is not one of the choices", s);
                    fix = "use one of: " + list;
                    return value;
                }
            }
            break;
        case OptionType::Path: {
            if (!value.is_string()) {
                error = fmt::format("expected a file path, got {}", value.dump());
                return value;
            }
            std::filesystem::path p = value.get<std::string>();
            // Special words (e.g. "site") stay as they are when listed as choices.
            for (const auto& c : m_choices)
                if (value.get<std::string>() == c) return value;
            if (p.is_relative()) p = std::filesystem::path(baseDir) / p;
            p = p.lexically_normal();
            if (m_mustExist && !std::filesystem::exists(p)) {
                error = fmt::format("file '{}' does not exist", p.string());
                fix = "check the path (relative paths are read from the config file's folder)";
                return value;
            }
            if (m_check) error = m_check(json(p.string()));
            return json(p.string());
        }
        case OptionType::NumberList: {
            if (!value.is_array()) {
                error = fmt::format("expected a list of numbers, got {}", value.dump());
                fix = "write a YAML list: [1, 2, 3]";
                return value;
            }
            if (value.size() < m_minSize || value.size() > m_maxSize) {
                error = m_minSize == m_maxSize
                            ? fmt::format("expected {} numbers, got {}", m_minSize, value.size())
                            : fmt::format("expected between {} and {} numbers, got {}", m_minSize, m_maxSize, value.size());
                return value;
            }
            json out = json::array();
            for (std::size_t i = 0; i < value.size(); ++i) {
                double x = 0;
                if (!parseNumber(value[i], m_unit, x, error, fix)) {
                    error = fmt::format("item {}: {}", i, error);
                    return value;
                }
                const std::string r = checkRange(x);
                if (!r.empty()) {
                    error = fmt::format("item {}: {}", i, r);
                    return value;
                }
                out.push_back(x);
            }
            if (m_check) error = m_check(out);
            return out;
        }
        case OptionType::StringList:
            if (!value.is_array()) {
                error = fmt::format("expected a list of strings, got {}", value.dump());
                return value;
            }
            for (const auto& item : value) {
                if (!item.is_string()) {
                    error = fmt::format("expected a list of strings, item {} is not", item.dump());
                    return value;
                }
                if (!m_choices.empty()) {
                    bool found = false;
                    for (const auto& c : m_choices) found = found || c == item.get<std::string>();
                    if (!found) {
                        std::string list;
                        for (const auto& c : m_choices) list += (list.empty() ? "" : ", ") + c;
                        error = fmt::format("'{}' is not one of the choices", item.get<std::string>());
                        fix = "use one of: " + list;
                        return value;
                    }
                }
            }
            break;
        case OptionType::PathList: {
            if (!value.is_array()) {
                error = fmt::format("expected a list of file paths, got {}", value.dump());
                fix = "write a YAML list: [a.gpkg, b.tif]";
                return value;
            }
            json out = json::array();
            for (std::size_t i = 0; i < value.size(); ++i) {
                if (!value[i].is_string()) {
                    error = fmt::format("item {}: expected a file path, got {}", i, value[i].dump());
                    return value;
                }
                std::filesystem::path p = value[i].get<std::string>();
                if (p.is_relative()) p = std::filesystem::path(baseDir) / p;
                p = p.lexically_normal();
                if (m_mustExist && !std::filesystem::exists(p)) {
                    error = fmt::format("item {}: file '{}' does not exist", i, p.string());
                    fix = "check the path (relative paths are read from the config file's folder)";
                    return value;
                }
                out.push_back(p.string());
            }
            if (m_check) error = m_check(out);
            return out;
        }
        case OptionType::Json:
            break;
    }
    if (m_check) error = m_check(value);
    return value;
}

std::string OptionSpec::describe() const {
    std::string s = fmt::format("{} ({}", m_key, optionTypeName(m_type));
    if (!m_unit.empty()) s += ", " + m_unit;
    if (m_min || m_max) {
        s += ", ";
        s += m_min ? fmt::format("{}{}", m_minExclusive ? "(" : "[", *m_min) : "(-inf";
        s += m_max ? fmt::format(", {}{}", *m_max, m_maxExclusive ? ")" : "]") : ", inf)";
    }
    if (!m_choices.empty()) {
        std::string list;
        for (const auto& c : m_choices) list += (list.empty() ? "" : "|") + c;
        s += ", " + list;
    }
    s += ")";
    if (m_required)
        s += " required";
    else if (m_default)
        s += " default " + m_default->dump();
    s += ": " + m_help;
    return s;
}

OptionSpec& OptionSet::add(std::string key, OptionType type, std::string help) {
    m_specs.emplace_back(std::move(key), type, std::move(help));
    return m_specs.back();
}

const OptionSpec* OptionSet::find(const std::string& key) const {
    for (const auto& s : m_specs)
        if (s.key() == key) return &s;
    return nullptr;
}

}  // namespace rockslide
