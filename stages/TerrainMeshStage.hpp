#pragma once
// terrain.mesh: the ingested DEM -> wall triangles (greedy-insertion TIN) with surface ids:
// mesh.h5 (LOCAL frame), mesh.vtp, mesh.json.
#include "pipeline/Stage.hpp"

namespace rockslide {

class TerrainMeshStage : public Stage {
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
