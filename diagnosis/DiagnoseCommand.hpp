#pragma once
// The commands `rockslide diagnose` and `rockslide twin` (docs/diagnosis.md): the parts of the
// diagnosis that touch files and processes, kept apart from the algorithm (Diagnosis.hpp).
//
// Both check the config (every stage's options) and the observation before any simulation runs,
// run the config's terrain stages in this process, then every simulation as a child
// `rockslide run` (--jobs N of them at once, one thread each) into DIR/runs/ (twin: DIR.runs/),
// where the keyed stage folders are shared: the terrain and each seed's source are made once.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnosis/Diagnosis.hpp"

namespace rockslide {

class Registry;
class ProcessSlots;

struct DiagnoseRequest {
    std::filesystem::path config, observation, outDir;
    std::vector<std::string> overrides;  // --set, applied to every run
    int jobs = 2;  // simulations at once on this machine (when `slots` is null)
    // Not null: where the simulations run instead (the ranks of an mpirun job,
    // ensemble/MpiSlots.hpp).
    std::shared_ptr<ProcessSlots> slots;
    DiagnosisOptions options;
};

// Runs the diagnosis and writes DIR/diagnosis.json, DIR/diagnosis.md, DIR/residual_before.tif,
// DIR/residual_after.tif and DIR/mass_along_path.csv (atomically, the JSON last).
DiagnosisResult runDiagnoseCommand(const DiagnoseRequest& request, const Registry& registry);

// The effects a twin can withhold: the diagnosis's answers but `unexplained`, and
// `terrain_change` (a berm across the path that the diagnosed terrain lacks), whose right
// answer is `unexplained`.
const std::vector<std::string>& twinEffects();

struct TwinRequest {
    std::filesystem::path config, outDir;
    std::string effect;
    std::uint64_t seed = 1;
    std::vector<std::string> overrides;
};

// Draws the effect's place and strength from the seed (docs/diagnosis.md gives the ranges), runs
// the config with it and the source seed config + 1000 + seed (never one a diagnosis uses),
// writes the observation (deposit_thickness.tif: deposit minus erosion depth, observation.yaml:
// run-out and its uncertainty) to DIR and the truth to DIR.truth.json beside it; returns the
// truth.
nlohmann::json runTwinCommand(const TwinRequest& request, const Registry& registry);

}  // namespace rockslide
