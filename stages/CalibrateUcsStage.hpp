#pragma once
// `calibrate.ucs`: the Table 2 calibration. Runs the strain-controlled UCS test of a
// 4 m x 2 m cylinder of ~2145 bonded spheres with the given (Table 1) micro-parameters, reports
// E, nu, UCS beside the paper's numerical sample, then (calibrate: true) searches
// micro-parameters reproducing the lab values within the tolerance and writes them as a YAML
// config fragment. No inputs.
#include "pipeline/Stage.hpp"

namespace rockslide {

class CalibrateUcsStage : public Stage {
public:
    std::string name() const override { return "calibrate.ucs"; }
    std::string summary() const override {
        return "UCS test of a bonded-sphere cylinder (Table 2) and calibration of micro-parameters";
    }
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override { return {}; }
    void run(StageContext& ctx) const override;
};

}  // namespace rockslide
