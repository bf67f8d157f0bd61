#pragma once
// The `analyse` stage: deposit, post-event DEM, outline, maxima rasters, metrics.json,
// cross-section profiles, velocity fields, and the comparison with an observation when one is
// given. A thin adapter: the computation is in analysis/ (DepositAnalysis,
// ObservationComparison), the file formats in terrain/RasterIo and pipeline/Hdf5File.
#include "pipeline/Stage.hpp"

namespace rockslide {

class AnalyseStage : public Stage {
  public:
    std::string name() const override { return "analyse"; }
    std::string summary() const override;
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override;
    void validate(const Options& options, Validator& v) const override;
    std::vector<std::filesystem::path> externalFiles(const Options& options) const override;
    // 2: along-path run-out no longer capped at the polyline end; path_field_toe_chainage_m.
    int version() const override { return 4; }
    void run(StageContext& ctx) const override;
};

}  // namespace rockslide
