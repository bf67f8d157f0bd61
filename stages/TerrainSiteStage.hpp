#pragma once
// terrain.site: generates the synthetic site (the Wenjiagou reconstruction, or the tiny test
// chute): dem.tif, source_thickness.tif, source_parts.tif/.geojson, surface_ids.tif, site.json.
#include "pipeline/Stage.hpp"

namespace rockslide {

class TerrainSiteStage : public Stage {
public:
    std::string name() const override;
    // 2: the path runs on across the river (field_toe marks the old end); profile lines re-placed.
    int version() const override { return 2; }
    std::string summary() const override;
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override;
    void validate(const Options& options, Validator& v) const override;
    std::vector<std::filesystem::path> externalFiles(const Options& options) const override;
    void run(StageContext& ctx) const override;
};

}  // namespace rockslide
