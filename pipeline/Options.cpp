#include "pipeline/Options.hpp"

#include "pipeline/Errors.hpp"

namespace rockslide {

Options::Options(std::string section, nlohmann::json values)
    : m_section(std::move(section)), m_values(std::move(values)) {}

const nlohmann::json& Options::at(const std::string& key) const {
    auto it = m_values.find(key);
    // A stage asking for an option it never declared is a programming error, not a user's.
    if (it == m_values.end()) throw Error("stage " + m_section + " reads undeclared option '" + key + "'");
    return *it;
}

bool Options::has(const std::string& key) const { return m_values.contains(key); }
bool Options::isNull(const std::string& key) const { return at(key).is_null(); }
bool Options::flag(const std::string& key) const { return at(key).get<bool>(); }
std::int64_t Options::integer(const std::string& key) const { return at(key).get<std::int64_t>(); }
double Options::number(const std::string& key) const { return at(key).get<double>(); }
std::string Options::string(const std::string& key) const { return at(key).get<std::string>(); }
std::string Options::path(const std::string& key) const { return at(key).get<std::string>(); }
std::vector<double> Options::numbers(const std::string& key) const { return at(key).get<std::vector<double>>(); }
std::vector<std::string> Options::strings(const std::string& key) const { return at(key).get<std::vector<std::string>>(); }
const nlohmann::json& Options::raw(const std::string& key) const { return at(key); }

}  // namespace rockslide
