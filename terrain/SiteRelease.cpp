#include "terrain/SiteRelease.hpp"

#include <algorithm>
#include <cmath>

#include "pipeline/Errors.hpp"

namespace rockslide {

std::vector<SiteReleasePart> siteReleaseFromJson(const nlohmann::json& site, const std::string& file) {
    std::vector<SiteReleasePart> out;
    if (!site.is_object() || !site.contains("release")) return out;
    const auto& release = site["release"];
    if (!release.is_object() || !release.contains("parts") || !release["parts"].is_array() ||
        release["parts"].empty())
        throw IoError(file, "release.parts must be a non-empty list of the source parts", "rerun terrain.site");
    const auto& parts = release["parts"];
    for (std::size_t k = 0; k < parts.size(); ++k) {
        const auto& p = parts[k];
        const std::string at = "release.parts[" + std::to_string(k) + "]";
        const auto number = [&](const char* key) {
            if (!p.contains(key) || !p[key].is_number() || !std::isfinite(p[key].get<double>()))
                throw IoError(file, at + "." + key + " must be a number", "rerun terrain.site");
            return p[key].get<double>();
        };
        if (!p.is_object() || !p.contains("part") || !p["part"].is_number_integer())
            throw IoError(file, at + ".part must be the part's id (an integer 1..N)", "rerun terrain.site");
        SiteReleasePart r;
        r.id = p["part"].get<int>();
        r.name = p.contains("name") && p["name"].is_string() ? p["name"].get<std::string>() : std::to_string(r.id);
        r.releaseTimeS = number("release_time_s");
        const auto& v = p.contains("initial_velocity_m_s") ? p["initial_velocity_m_s"] : nlohmann::json();
        if (!v.is_array() || v.size() != 3 ||
            !std::all_of(v.begin(), v.end(), [](const nlohmann::json& c) { return c.is_number(); }))
            throw IoError(file, at + ".initial_velocity_m_s must be [east, north, up] in m/s", "rerun terrain.site");
        for (int d = 0; d < 3; ++d) r.initialVelocity[d] = v[d].get<double>();
        if (p.contains("monitors")) {
            if (!p["monitors"].is_number_integer() || p["monitors"].get<long long>() < 0)
                throw IoError(file, at + ".monitors must be a count >= 0", "rerun terrain.site");
            r.monitors = p["monitors"].get<int>();
        }
        out.push_back(r);
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    for (std::size_t k = 0; k < out.size(); ++k)
        if (out[k].id != static_cast<int>(k) + 1)
            throw IoError(file,
                          "release.parts' ids must be 1.." + std::to_string(out.size()) + ", each once (part " +
                              std::to_string(k + 1) + (out[k].id > static_cast<int>(k) + 1 ? " is missing)" : " is repeated)"),
                          "number the parts 1..N without gaps");
    for (std::size_t a = 0; a < out.size(); ++a)
        for (std::size_t b = a + 1; b < out.size(); ++b)
            if (out[a].name == out[b].name)
                throw IoError(file, "parts " + std::to_string(out[a].id) + " and " + std::to_string(out[b].id) +
                                        " are both named '" + out[a].name + "'",
                              "give each part its own name");
    return out;
}

std::string sitePartName(const std::vector<std::string>& names, int id) {
    if (id >= 1 && id <= static_cast<int>(names.size())) return names[static_cast<std::size_t>(id) - 1];
    static const char* const paper[3] = {"I", "II", "III"};
    return id >= 1 && id <= 3 ? paper[id - 1] : std::to_string(id);
}

std::string sitePartName(const std::vector<SiteReleasePart>& parts, int id) {
    std::vector<std::string> names;
    for (const auto& p : parts) names.push_back(p.name);
    return sitePartName(names, id);
}

}  // namespace rockslide
