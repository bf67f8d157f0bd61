#pragma once
// `source`: fills the source volume (slip surface = terrain.ingest's dem.tif, thickness and
// parts = terrain.site's rasters) with bonded spheres; writes source.h5 and source.json.
#include "pipeline/Stage.hpp"

namespace rockslide {

class SourceStage : public Stage {
public:
    std::string name() const override { return "source"; }
    std::string summary() const override {
        return "pack the source mass with spheres (radius expansion), its parts 1..P, bonds, monitors";
    }
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override {
        return {"terrain.site", "terrain.ingest"};
    }
    // particle_count against the monitors it must hold.
    void validate(const Options& options, Validator& v) const override;
    void run(StageContext& ctx) const override;
};

}  // namespace rockslide
