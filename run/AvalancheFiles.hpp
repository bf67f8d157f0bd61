#pragma once
// The files around one avalanche run: what it starts from (the source stage's source.h5, the
// terrain.mesh stage's mesh.h5, terrain.site's site.json), read and checked against each other,
// and what it reports when it has finished (summary.json's numbers). The simulate stage adapts
// these to the pipeline's folders and options.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "run/AvalancheRun.hpp"
#include "run/SourceFile.hpp"
#include "terrain/SiteRelease.hpp"
#include "terrain/TinMesher.hpp"

namespace rockslide {

struct AvalancheInputs {
    SourceParticles source;
    TinResult tin;                         // mesh.h5, in the source's local frame
    std::vector<Point2> path;              // site.json's path, local frame (the front's chainage)
    std::vector<SiteReleasePart> release;  // site.json's release.parts; empty when it has none
    int parts = 0;                         // P: the source's parts, 1..P
};

// Throws IoError naming the file and the stage to rerun when a file is missing or malformed,
// mesh.h5's local origin is not source.h5's, the source's part ids are not 1..P without gaps,
// or site.json's release.parts are not the source's P parts.
AvalancheInputs readAvalancheInputs(const std::filesystem::path& sourceFile, const std::filesystem::path& meshFile,
                                    const std::filesystem::path& siteFile);

// summary.json of a finished run, without its provenance: the run's RunSummary, the settling,
// the wall time, the part stop times under the site's part names and, with entrainment on, the
// volumes (`sourceVolume`: the source's bulk m^3).
nlohmann::json runSummaryJson(const AvalancheRun& run, const SettleReport& settled,
                              const std::vector<SiteReleasePart>& release, double wallSeconds, double sourceVolume);

}  // namespace rockslide
