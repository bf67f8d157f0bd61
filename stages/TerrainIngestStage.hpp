#pragma once
// terrain.ingest: any GDAL raster DEM (or terrain.site's when dem is "site") -> a north-up
// DEM in a projected metric CRS, cropped and hole-filled: dem.tif, ingest.json.
#include "pipeline/Stage.hpp"

namespace rockslide {

class TerrainIngestStage : public Stage {
public:
    std::string name() const override;
    std::string summary() const override;
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override;
    void validate(const Options& options, Validator& v) const override;
    std::vector<std::filesystem::path> externalFiles(const Options& options) const override;
    void run(StageContext& ctx) const override;
};

}  // namespace rockslide
