#pragma once
// site.json's release.parts as the stages downstream of terrain.site read them: the source parts
// 1..N with their names, release times, initial velocities and monitoring particles. Any number
// of parts N >= 1 (Wenjiagou: three, I, II, III).
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rockslide {

struct SiteReleasePart {
    int id = 0;                               // 1..N
    std::string name;                         // as the site names it ("I"; "1" by default)
    double releaseTimeS = 0.0;                // s
    std::array<double, 3> initialVelocity{};  // m/s, east, north, up
    int monitors = -1;                        // monitoring particles; -1: site.json gives none
};

// The parts in id order. Empty when site.json has no "release" (a site written by hand without
// one); throws IoError naming `file` and the key when release.parts is malformed or its ids are
// not 1..N, each once.
std::vector<SiteReleasePart> siteReleaseFromJson(const nlohmann::json& site, const std::string& file);

// The name of part `id` (1-based) from `parts`; without an entry (a site.json written without
// release.parts): the paper's I, II, III for 1..3, else the number.
std::string sitePartName(const std::vector<SiteReleasePart>& parts, int id);
std::string sitePartName(const std::vector<std::string>& names, int id);

}  // namespace rockslide
