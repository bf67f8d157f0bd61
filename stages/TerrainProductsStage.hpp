#pragma once
// terrain.products: what a GIS user expects: dem.tif, hillshade.tif, slope.tif (deg),
// source_thickness.tif, source_parts.geojson (site CRS), source_parts.gpkg (site CRS) and
// source_parts_wgs84.geojson (RFC 7946).
#include "pipeline/Stage.hpp"

namespace rockslide {

class TerrainProductsStage : public Stage {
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
