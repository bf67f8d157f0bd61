#include "run/AvalancheFiles.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "pipeline/JsonNumber.hpp"
#include "run/RunMetrics.hpp"
#include "run/SimulationFile.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/SiteData.hpp"

namespace rockslide {

AvalancheInputs readAvalancheInputs(const std::filesystem::path& sourceFile, const std::filesystem::path& meshFile,
                                    const std::filesystem::path& siteFile) {
    AvalancheInputs in;
    in.source = readSourceFile(sourceFile);
    in.tin = readMeshHdf5(meshFile);
    if (std::abs(in.tin.originX - in.source.originX) > 1e-6 || std::abs(in.tin.originY - in.source.originY) > 1e-6)
        throw IoError(meshFile.string(), "its local origin differs from source.h5's", "rerun source after terrain.mesh");
    // The front is a chainage along the whole path (past the field toe, and on past the
    // polyline's last vertex: never capped at its end).
    const nlohmann::json site = readJsonFile(siteFile);
    in.path = sitePathFromJson(site, siteFile.string()).points;
    for (auto& q : in.path) q = {q[0] - in.source.originX, q[1] - in.source.originY};
    try {
        in.parts = sourcePartCount(in.source.part);
    } catch (const Error& e) {
        throw IoError(sourceFile.string(), std::string("/particles/part: ") + e.what(), "rerun the source stage");
    }
    in.release = siteReleaseFromJson(site, siteFile.string());
    if (!in.release.empty() && static_cast<int>(in.release.size()) != in.parts)
        throw IoError(sourceFile.string(),
                      fmt::format("holds {} part(s), site.json's release.parts {}", in.parts, in.release.size()),
                      "rerun source after terrain.site");
    return in;
}

nlohmann::json runSummaryJson(const AvalancheRun& run, const SettleReport& settled,
                              const std::vector<SiteReleasePart>& release, double wallSeconds, double sourceVolume) {
    const RunSummary r = run.summary();
    nlohmann::json stopTimes = nlohmann::json::object();
    for (int g = 0; g < run.parts(); ++g)
        stopTimes[sitePartName(release, g + 1)] = numberOrNull(r.partStopTime[static_cast<std::size_t>(g)]);
    nlohmann::json summary = {
        {"peak_speed_m_s", r.peakSpeed},
        {"peak_speed_time_s", r.peakSpeedTime},
        {"part_stop_time_s", stopTimes},
        {"bonds", r.bonds},
        {"bonds_broken", r.bondsBroken},
        {"bonds_broken_tension", r.bondsBrokenTension},
        {"bonds_broken_fraction_20s", r.bondsBrokenFraction20s},
        {"particles_lost", r.particlesLost},
        {"settle_largest_move_m", settled.largestMove},
        {"settle_largest_move_radii", settled.largestMoveRadii},
        {"particles_lifted_above_mesh", settled.lifted},
        {"wall_time_s", wallSeconds},
        {"simulated_time_s", r.simulatedTime},
        {"stopped_early", run.stoppedEarly()},
        {"timestep_s", r.timestep},
        {"steps", r.steps},
        {"final_front_position_m", r.finalFront},
        {"n_particles", run.engine().size()},
        {"loop_time_s", r.loopSeconds},
        {"loop_steps", r.loopSteps},
        {"particle_steps_per_s", r.particleStepsPerSecond},
        {"threads", r.threads},
        {"neighbour_rebuilds", r.neighbourRebuilds},
    };
    if (const dem::EntrainmentModule* mod = run.entrainment()) {
        double deposit = 0.0;
        for (std::size_t i = 0; i < run.engine().size(); ++i) deposit += mod->bulkVolume(run.engine(), static_cast<std::int32_t>(i));
        summary["entrainment"] = {
            {"source_volume_m3", sourceVolume},
            {"entrained_volume_m3", mod->entrainedVolume()},
            {"entrained_mass_kg", mod->entrainedMass()},
            {"deposit_volume_m3", deposit},
            {"work_of_entrainment_j", mod->captureLoss()},
            {"supplied_energy_j", mod->suppliedEnergy()},
            {"lift_energy_j", mod->liftEnergy()},
        };
    }
    return summary;
}

}  // namespace rockslide
