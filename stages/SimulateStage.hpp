#pragma once
// `simulate`: the avalanche. Builds the engine from source.h5 (spheres, parts, bonds,
// monitors) and terrain.mesh's mesh.h5 (walls), holds each part fixed until its release time,
// gives it the Table 3 initial velocity (paper frame X/Y/Z, rotated into east/north/up by
// frame_y_azimuth_deg), runs to end_time_s or until the mass has stopped, and writes
// simulation.h5 (snapshots, 0.1 s series, bond breaks) and summary.json. Checkpoints in the
// stage's scratch folder: a killed run resumes from the last one. The run itself is library
// code (run/AvalancheRun); this stage maps options to its settings and its errors to config
// keys, checks the step count before it starts, and writes the outputs.
#include "pipeline/Stage.hpp"

namespace rockslide {

class SimulateStage : public Stage {
public:
    std::string name() const override { return "simulate"; }
    // 2: per-particle timestep, half-list kernel, centres below the mesh lifted, rolling resistance.
    // 3: snapshot k at the first step with t >= k x snapshot_interval_s (they drifted later).
    int version() const override { return 5; }
    std::string summary() const override {
        return "run the bonded-particle avalanche on the terrain mesh with staged release";
    }
    void declareOptions(OptionSet& options) const override;
    std::vector<std::string> inputs(const Options& options) const override {
        return {"source", "terrain.mesh", "terrain.site"};
    }
    void validate(const Options& options, Validator& v) const override;
    std::vector<std::filesystem::path> externalFiles(const Options& options) const override;
    void run(StageContext& ctx) const override;
    // The latest simulated time a run of these options reaches (it stops earlier once the mass
    // is at rest), for other stages' rules; the option that sets it is simulate.end_time_s.
    static double maxSimulatedTime(const Options& options) { return options.number("end_time_s"); }
    // The config key of an engine parameter (dem::ParameterError::field()) or of a run setting
    // that a guard rail names (RunGuardError::causes()).
    static std::string configKey(const std::string& field);

private:
    void runAvalanche(StageContext& ctx) const;
};

}  // namespace rockslide
