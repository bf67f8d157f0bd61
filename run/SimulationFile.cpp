#include "run/SimulationFile.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/Provenance.hpp"
#include "run/RunMetrics.hpp"

namespace rockslide {

namespace {

constexpr const char* kFix = "rerun simulate";

std::vector<double> optional(const Hdf5File& h, const std::string& path) {
    return h.exists(path) ? h.readDoubles(path) : std::vector<double>{};
}

void requireSize(const SimulationFile& s, const std::string& dataset, std::size_t size, std::size_t expected,
                 const std::string& shape) {
    if (size != expected)
        throw IoError(s.file.string(),
                      dataset + " has " + std::to_string(size) + " values, not " + shape + " = " + std::to_string(expected),
                      kFix);
}

std::vector<double> need(const Hdf5File& h, const std::string& path) { return requiredDoubles(h, path, kFix); }
std::vector<std::int32_t> needInts(const Hdf5File& h, const std::string& path) { return requiredInts(h, path, kFix); }

}  // namespace

std::vector<double> requiredDoubles(const Hdf5File& h, const std::string& dataset, const std::string& fix) {
    if (!h.exists(dataset)) throw IoError(h.path().string(), "has no dataset " + dataset, fix);
    return h.readDoubles(dataset);
}

std::vector<std::int32_t> requiredInts(const Hdf5File& h, const std::string& dataset, const std::string& fix) {
    if (!h.exists(dataset)) throw IoError(h.path().string(), "has no dataset " + dataset, fix);
    return h.readInts(dataset);
}

nlohmann::json readJsonFile(const std::filesystem::path& file) {
    try {
        return nlohmann::json::parse(readFile(file));
    } catch (const nlohmann::json::exception& e) {
        throw IoError(file.string(), std::string("not valid JSON: ") + e.what());
    }
}

SimulationFile readSimulationFile(const std::filesystem::path& file) {
    if (!std::filesystem::exists(file)) throw IoError(file.string(), "does not exist", kFix);
    const Hdf5File h(file, Hdf5File::Mode::ReadOnly);
    SimulationFile s;
    s.file = file;
    for (const char* a : {"origin_x", "origin_y"})
        if (!h.hasAttribute("/", a)) throw IoError(file.string(), std::string("has no root attribute '") + a + "'", kFix);
    s.originX = h.numberAttribute("/", "origin_x");
    s.originY = h.numberAttribute("/", "origin_y");
    s.epsg = h.hasAttribute("/", "epsg") ? static_cast<int>(h.numberAttribute("/", "epsg")) : 0;
    s.frameYAzimuthDeg = h.hasAttribute("/", "frame_y_azimuth_deg") ? h.numberAttribute("/", "frame_y_azimuth_deg") : std::nan("");

    s.timestep = h.hasAttribute("/", "timestep_s") ? h.numberAttribute("/", "timestep_s") : std::nan("");

    s.radius = need(h, "/particles/radius");
    s.part = needInts(h, "/particles/part");
    const std::size_t n = s.radius.size();
    requireSize(s, "/particles/part", s.part.size(), n, "N");
    try {
        s.parts = sourcePartCount(s.part);
    } catch (const Error& e) {
        throw IoError(file.string(), std::string("/particles/part: ") + e.what(), kFix);
    }
    const std::size_t P = static_cast<std::size_t>(s.parts);
    s.snapshotTime = need(h, "/snapshots/time");
    s.snapshotPosition = need(h, "/snapshots/position");
    s.snapshotVelocity = need(h, "/snapshots/velocity");
    const std::size_t snaps = s.snapshotTime.size();
    requireSize(s, "/snapshots/position", s.snapshotPosition.size(), snaps * n * 3, "S x N x 3");
    requireSize(s, "/snapshots/velocity", s.snapshotVelocity.size(), snaps * n * 3, "S x N x 3");
    s.snapshotVolumeFactor = optional(h, "/snapshots/volume_factor");
    if (!s.snapshotVolumeFactor.empty())
        requireSize(s, "/snapshots/volume_factor", s.snapshotVolumeFactor.size(), snaps * n, "S x N");

    s.seriesTime = need(h, "/series/time");
    const std::size_t t = s.seriesTime.size();
    s.maxSpeed = need(h, "/series/max_speed");
    s.meanSpeed = need(h, "/series/mean_speed");
    requireSize(s, "/series/max_speed", s.maxSpeed.size(), t, "T");
    requireSize(s, "/series/mean_speed", s.meanSpeed.size(), t, "T");
    s.frontPosition = optional(h, "/series/front_position");
    if (!s.frontPosition.empty()) requireSize(s, "/series/front_position", s.frontPosition.size(), t, "T");
    s.partSpeedP95 = optional(h, "/series/part_speed_p95");
    if (!s.partSpeedP95.empty()) requireSize(s, "/series/part_speed_p95", s.partSpeedP95.size(), t * P, "T x P");
    s.density = optional(h, "/particles/density");
    if (!s.density.empty()) requireSize(s, "/particles/density", s.density.size(), n, "N");
    const auto series = [&](std::vector<double>& v, const std::string& path) {
        v = optional(h, path);
        if (!v.empty()) requireSize(s, path, v.size(), t, "T");
    };
    series(s.kineticEnergy, "/series/kinetic_energy");
    series(s.potentialEnergy, "/series/potential_energy");
    series(s.elasticEnergy, "/series/elastic_energy");
    series(s.dissipatedFriction, "/series/dissipated_friction");
    series(s.dissipatedDamping, "/series/dissipated_damping");
    series(s.entrainedVolume, "/series/entrained_volume");
    series(s.entrainmentWork, "/series/dissipated_entrainment");
    series(s.entrainmentSupplied, "/series/supplied_entrainment");
    s.partReleaseTime = optional(h, "/parts/release_time");
    s.partStopTime = optional(h, "/parts/stop_time");
    if (!s.partReleaseTime.empty()) requireSize(s, "/parts/release_time", s.partReleaseTime.size(), P, "P");
    if (!s.partStopTime.empty()) requireSize(s, "/parts/stop_time", s.partStopTime.size(), P, "P");
    s.stopSpeed = h.exists("/parts/stop_time") && h.hasAttribute("/parts/stop_time", "stop_speed_m_s")
                      ? h.numberAttribute("/parts/stop_time", "stop_speed_m_s")
                      : std::nan("");
    s.monitorPart = needInts(h, "/monitors/part");
    const std::size_t m = s.monitorPart.size();
    if (h.exists("/monitors/ids")) {
        s.monitorIds = h.readInts("/monitors/ids");
        if (s.monitorIds.size() != m) throw IoError(file.string(), "/monitors/ids and /monitors/part differ in length", kFix);
    }
    s.monitorVelocity = need(h, "/series/monitor_velocity");
    requireSize(s, "/series/monitor_velocity", s.monitorVelocity.size(), t * m * 3, "T x M x 3");
    s.monitorVelocityPaper = optional(h, "/series/monitor_velocity_paper");
    if (!s.monitorVelocityPaper.empty())
        requireSize(s, "/series/monitor_velocity_paper", s.monitorVelocityPaper.size(), t * m * 3, "T x M x 3");

    s.brokenBonds = need(h, "/series/broken_bonds");
    requireSize(s, "/series/broken_bonds", s.brokenBonds.size(), t, "T");
    s.brokenBondsByPart = optional(h, "/series/broken_bonds_by_part");
    if (!s.brokenBondsByPart.empty())
        requireSize(s, "/series/broken_bonds_by_part", s.brokenBondsByPart.size(), t * P, "T x P");
    if (h.exists("/bonds/pairs")) {
        s.bondPairs = h.readInts("/bonds/pairs");
        if (s.bondPairs.size() % 2) throw IoError(file.string(), "/bonds/pairs is not B x 2", kFix);
        s.bondBreakTime = optional(h, "/bonds/break_time");
        if (!s.bondBreakTime.empty())
            requireSize(s, "/bonds/break_time", s.bondBreakTime.size(), s.bondPairs.size() / 2, "B");
        if (h.exists("/bonds/break_mode")) {
            s.bondBreakMode = h.readInts("/bonds/break_mode");
            if (s.bondBreakMode.size() != s.bondPairs.size() / 2)
                throw IoError(file.string(), "/bonds/break_mode is not B long", kFix);
        }
    }
    return s;
}

void writeSimulationFile(const std::filesystem::path& file, const SimulationFile& s, const Provenance& provenance) {
    const std::size_t n = s.particles(), T = s.seriesTime.size(), S = s.snapshots(), M = s.monitorPart.size();
    const std::size_t B = s.bondPairs.size() / 2;
    const std::size_t P = s.part.empty() ? 0 : static_cast<std::size_t>(std::max(0, *std::max_element(s.part.begin(), s.part.end())));
    Hdf5File h5(file, Hdf5File::Mode::Create);
    h5.setAttribute("/", "origin_x", s.originX);
    h5.setAttribute("/", "origin_y", s.originY);
    h5.setAttribute("/", "epsg", static_cast<std::int64_t>(s.epsg));
    h5.setAttribute("/", "n_particles", static_cast<std::int64_t>(n));
    h5.setAttribute("/", "frame_y_azimuth_deg", s.frameYAzimuthDeg);
    h5.setAttribute("/", "timestep_s", s.timestep);
    h5.stampProvenance(provenance);
    h5.write("particles/radius", s.radius, "m", "particle radii");
    h5.write("particles/part", s.part, "1",
             "source part of each particle, 1..P (site.json's release.parts; Wenjiagou 1 = I, 2 = II, 3 = III)");
    h5.write("particles/density", s.density, "kg/m^3", "particle densities");
    h5.write("monitors/ids", s.monitorIds, "1",
             "the particle index (0-based) of each monitoring point, by part, then by number");
    h5.write("monitors/part", s.monitorPart, "1", "the source part of each monitoring point");
    h5.write("snapshots/time", s.snapshotTime, "s",
             "simulated time of each snapshot: the first step at or after each multiple of snapshot_interval_s, "
             "and the end");
    h5.write("snapshots/position", s.snapshotPosition, "m", "every particle's centre (x, y, z) at each snapshot",
             {S, n, 3});
    h5.write("snapshots/velocity", s.snapshotVelocity, "m/s",
             "every particle's velocity (east, north, up) at each snapshot", {S, n, 3});
    h5.write("bonds/pairs", s.bondPairs, "1", "the two particle indices (0-based) of each parallel bond", {B, 2});
    h5.write("bonds/break_time", s.bondBreakTime, "s", "when each bond broke; NaN if intact at the end");
    h5.write("bonds/break_mode", s.bondBreakMode, "1", "how each bond ended: 0 intact, 1 broken in tension, 2 in shear");
    h5.write("series/time", s.seriesTime, "s", "sample times of the series (every series_interval_s)");
    h5.write("series/monitor_velocity", s.monitorVelocity, "m/s", "each monitoring point's velocity (east, north, up)",
             {T, M, 3});
    h5.write("series/monitor_velocity_paper", s.monitorVelocityPaper, "m/s",
             "each monitoring point's velocity in the paper's X, Y, Z", {T, M, 3});
    h5.write("series/broken_bonds", s.brokenBonds, "1", "number of bonds broken so far");
    h5.write("series/broken_bonds_by_part", s.brokenBondsByPart, "1",
             "number of bonds broken so far in each source part", {T, P});
    h5.write("series/kinetic_energy", s.kineticEnergy, "J", "kinetic energy, translational plus rotational");
    h5.write("series/potential_energy", s.potentialEnergy, "J",
             "gravitational potential energy, -m g . x summed (zero at the local origin)");
    h5.write("series/elastic_energy", s.elasticEnergy, "J", "energy stored in contact and bond springs");
    h5.write("series/dissipated_friction", s.dissipatedFriction, "J",
             "energy dissipated by sliding friction and rolling resistance since the start");
    h5.write("series/dissipated_damping", s.dissipatedDamping, "J",
             "energy dissipated by the contact dashpots since the start, plus the elastic energy released by "
             "broken bonds");
    h5.write("series/max_speed", s.maxSpeed, "m/s", "the fastest particle's speed");
    h5.write("series/mean_speed", s.meanSpeed, "m/s", "mean particle speed");
    h5.write("series/front_position", s.frontPosition, "m",
             "the front: 99th percentile of the particles' chainage along the path; NaN without a path");
    h5.write("series/part_speed_p95", s.partSpeedP95, "m/s",
             "95th percentile of the particle speeds in each source part", {T, P});
    if (!s.entrainedVolume.empty()) {  // written only when on: a run without it writes today's file
        h5.write("series/entrained_volume", s.entrainedVolume, "m^3",
                 "bulk volume entrained from the bed so far (basal entrainment)");
        h5.write("series/dissipated_entrainment", s.entrainmentWork, "J",
                 "energy dissipated so far bringing entrained bed material up to the flow's velocity");
        h5.write("series/supplied_entrainment", s.entrainmentSupplied, "J",
                 "potential energy brought in so far by entrained mass, -dm g . x at the eroding particle (the budget subtracts it)");
        h5.write("snapshots/volume_factor", s.snapshotVolumeFactor, "1",
                 "each particle's carried volume over its sphere's volume (1 at the start; grows with entrainment)",
                 {S, n});
    }
    h5.write("parts/release_time", s.partReleaseTime, "s", "release time of each source part (1..P)");
    h5.write("parts/stop_time", s.partStopTime, "s",
             "stop time of each source part (see the definition attribute); NaN: still moving at the end, or never moved");
    h5.setAttribute("parts/stop_time", "stop_speed_m_s", s.stopSpeed);
    h5.setAttribute("parts/stop_time", "definition",
                    partStopTimeDefinition() + "; NaN: still moving at the end, or never moved");
}

}  // namespace rockslide
