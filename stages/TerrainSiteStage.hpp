#pragma once
// terrain.site: the landslide's site, in one form for every kind: dem.tif (the bed the flow runs
// on), source_thickness.tif, source_parts.tif/.geojson, surface_ids.tif and site.json (parts,
// path, profiles, crown), plus the same site as the GIS files a user gives (inputs/). Kinds:
// `files` (a user's DEM, release polygons, thickness, path: terrain/UserSite.hpp), or the two
// bundled, generated sites (the Wenjiagou reconstruction, the tiny test chute).
#include "pipeline/Stage.hpp"

namespace rockslide {

class TerrainSiteStage : public Stage {
public:
    std::string name() const override;
    // 2: the path runs on across the river (field_toe marks the old end); profile lines re-placed.
    // 3: kind files; every kind also writes its GIS input form (inputs/), site_inputs.json.
    int version() const override { return 5; }
    std::string summary() const override;
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override;
    void validate(const Options& options, Validator& v) const override;
    std::vector<std::filesystem::path> externalFiles(const Options& options) const override;
    void run(StageContext& ctx) const override;
};

}  // namespace rockslide
