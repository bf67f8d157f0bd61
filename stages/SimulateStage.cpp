#include "stages/SimulateStage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "dem/Errors.hpp"
#include "run/AvalancheFiles.hpp"
#include "run/AvalancheRun.hpp"
#include "run/EntrainmentLayer.hpp"
#include "run/SimulationFile.hpp"
#include "run/WallFrictionMap.hpp"
#include "stages/BondOptions.hpp"
#include "terrain/FrictionMap.hpp"
#include "terrain/PaperFrame.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteRelease.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

namespace {

AvalancheSettings avalancheSettings(const Options& opt, int threads) {
    AvalancheSettings s;
    s.density = opt.number("density");
    s.normalStiffness = opt.number("contact_normal_stiffness_n_per_m");
    s.shearStiffness = opt.number("contact_shear_stiffness_n_per_m");
    s.ballFriction = opt.number("ball_friction");
    s.wallFriction = opt.number("wall_friction");
    if (const auto& bySurface = opt.raw("wall_friction_by_surface"); !bySurface.is_null())
        for (const auto& [id, mu] : bySurface.items()) s.wallFrictionBySurface[std::stoi(id)] = mu.get<double>();
    s.rollingFriction = opt.number("rolling_friction");
    s.velocityWeakening = opt.flag("velocity_weakening");
    s.weakFriction = opt.number("weak_friction");
    s.weakeningSpeed = opt.number("weakening_speed_m_per_s");
    s.ballWeakFriction = opt.isNull("ball_weak_friction") ? -1.0 : opt.number("ball_weak_friction");
    s.lockRotation = opt.flag("lock_rotation");
    s.restitution = opt.number("restitution");
    readParallelBondOptions(opt, s.bonds);
    s.timestepSafety = opt.number("timestep_safety");
    s.threads = threads;
    s.maxSpeed = opt.number("max_speed_m_s");
    s.frameYAzimuthDeg = opt.number("frame_y_azimuth_deg");
    s.endTime = opt.number("end_time_s");
    s.seriesInterval = opt.number("series_interval_s");
    s.snapshotInterval = opt.number("snapshot_interval_s");
    s.checkpointInterval = opt.number("checkpoint_interval_s");
    s.stopSpeed = opt.number("stop_speed_m_s");
    s.stopKineticFraction = opt.number("stop_kinetic_fraction");
    s.stopHold = opt.number("stop_hold_s");
    s.timestepUpdateInterval = opt.integer("timestep_update_interval_steps");
    s.settleSteps = opt.integer("settle_steps");
    s.maxSettleMoveRadii = opt.number("settle_max_move_radii");
    s.maxLostFraction = opt.number("max_lost_fraction");
    s.entrainment.growthRatePerM = opt.number("entrainment_growth_rate_per_m");
    s.entrainment.bedDensity = opt.number("entrainment_bed_density_kg_m3");
    s.entrainment.minSpeed = opt.number("entrainment_min_speed_m_s");
    s.entrainment.intervalSteps = opt.integer("entrainment_interval_steps");
    return s;
}

// Each part's release time and velocity (east/north/up): simulate.release_times_s and
// simulate.initial_velocities (the paper's X/Y/Z, frame_y_azimuth_deg) where given, else the
// site's (site.json's release.parts); one per part of the source. Throws ConfigError naming the
// key, the parts and the fix.
void applyRelease(const Options& opt, const std::vector<SiteReleasePart>& site, int parts, AvalancheSettings& s) {
    const auto count = static_cast<std::size_t>(parts);
    const std::string source = site.empty() ? fmt::format("the source (source.h5) has {} part(s)", parts)
                                            : fmt::format("the site has {} part(s) (terrain.site's site.json, release.parts)", parts);
    s.releaseTime.clear();
    s.releaseVelocity.clear();
    if (!opt.isNull("release_times_s")) {
        s.releaseTime = opt.numbers("release_times_s");
        if (s.releaseTime.size() != count)
            throw ConfigError("", "simulate.release_times_s",
                              fmt::format("{} release time(s), but {}", s.releaseTime.size(), source),
                              fmt::format("give {} release times, one per part, or null for the site's", parts));
    } else {
        if (site.empty())
            throw ConfigError("", "simulate.release_times_s", "is null (the site's), but site.json has no release.parts",
                              fmt::format("give {} release times, one per part", parts));
        for (const auto& p : site) s.releaseTime.push_back(p.releaseTimeS);
    }
    if (!opt.isNull("initial_velocities")) {
        const auto& list = opt.raw("initial_velocities");
        if (list.size() != count)
            throw ConfigError("", "simulate.initial_velocities", fmt::format("{} velocities, but {}", list.size(), source),
                              fmt::format("give {} [X, Y, Z] velocities, one per part, or null for the site's", parts));
        for (const auto& v : list)
            s.releaseVelocity.push_back(
                paperToLocal(dem::Vec3(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()), s.frameYAzimuthDeg));
    } else {
        if (site.empty())
            throw ConfigError("", "simulate.initial_velocities", "is null (the site's), but site.json has no release.parts",
                              fmt::format("give {} [X, Y, Z] velocities, one per part", parts));
        for (const auto& p : site)
            s.releaseVelocity.emplace_back(p.initialVelocity[0], p.initialVelocity[1], p.initialVelocity[2]);
    }
    if (*std::min_element(s.releaseTime.begin(), s.releaseTime.end()) >= s.endTime)
        throw ConfigError("", "simulate.release_times_s",
                          fmt::format("no part is released before end_time_s ({:g} s)", s.endTime),
                          "lower a release time or raise simulate.end_time_s");
}

// The options that set the timestep (the critical timestep of the stiffest contact or bond on
// the lightest particle, times the safety factor).
constexpr const char* kTimestepOptions =
    "simulate.density, simulate.contact_normal_stiffness_n_per_m, simulate.contact_shear_stiffness_n_per_m, "
    "simulate.pb_normal_stiffness_n_per_m3, simulate.pb_shear_stiffness_n_per_m3, simulate.pb_radius_multiplier, "
    "simulate.timestep_safety and the particle sizes (source.particle_count)";

std::string joinedKeys(const std::vector<std::string>& fields) {
    std::string out;
    for (const auto& f : fields) out += (out.empty() ? "" : ", ") + SimulateStage::configKey(f);
    return out;
}

// Refuses a fresh run whose step count (settling plus end time over the timestep) is above
// simulate.max_steps, naming the options that set the timestep.
void refuseEndlessRun(const AvalancheRun& run, std::int64_t maxSteps) {
    const double dt = run.runTimestep();
    const std::int64_t steps = run.estimatedSteps();
    if (steps > maxSteps)
        throw ConfigError("", "simulate.max_steps",
                          fmt::format("the run needs about {:.3g} steps (end_time_s {:.6g} s / timestep {:.3g} s + "
                                      "settle_steps {}), more than max_steps {}; the timestep is set by {}",
                                      static_cast<double>(steps), run.settings().endTime, dt,
                                      run.settings().settleSteps, maxSteps, kTimestepOptions),
                          "check those values (a density of 2,720 kg/m^3 and stiffness of 2e11 N/m give a "
                          "timestep near 1e-4 s), or raise simulate.max_steps if the run is meant to be this long");
}

// A GeoTIFF of this stage: its provenance in the metadata, one band described with its unit.
GeoTiffOptions tiffOptions(const StageContext& ctx, const std::string& band, const std::string& unit) {
    GeoTiffOptions tif;
    tif.metadata = ctx.provenance().attributes();
    tif.bandDescription = band;
    tif.unit = unit;
    return tif;
}

}  // namespace


void SimulateStage::declareOptions(OptionSet& o) const {
    o.add("end_time_s", OptionType::Number, "simulated duration").unit("s").defaultValue(115.0).min(0.0, true);
    o.add("release_times_s", OptionType::NumberList,
          "release time of each source part, one per part in part order (Wenjiagou: [0, 5, 10]); each part is "
          "held fixed until then; null: the site's (site.json's release.parts[].release_time_s)")
        .unit("s").nullable().defaultValue(nullptr).listSize(1, 1000).min(0.0);
    o.add("initial_velocities", OptionType::Json,
          "velocity of each source part at its release, one [X, Y, Z] per part in the paper's frame "
          "(frame_y_azimuth_deg; Wenjiagou's Table 3: [[-0.15, 0.18, -0.18], [-0.26, 0.22, -0.26], "
          "[-0.36, 0.21, -0.31]]), m/s; null: the site's (site.json's release.parts[].initial_velocity_m_s, "
          "east/north/up)")
        .nullable().defaultValue(nullptr)
        .check([](const nlohmann::json& j) -> std::string {
            if (j.is_null()) return "";
            if (!j.is_array() || j.empty()) return "must be a list of [X, Y, Z] velocities (m/s), one per part";
            for (std::size_t k = 0; k < j.size(); ++k) {
                const auto& v = j[k];
                if (!v.is_array() || v.size() != 3)
                    return "item " + std::to_string(k) + " must be [X, Y, Z] (m/s, the paper's frame)";
                for (const auto& c : v)
                    if (!c.is_number() || !std::isfinite(c.get<double>()))
                        return "item " + std::to_string(k) + " must hold three finite numbers (m/s)";
            }
            return "";
        });
    o.add("frame_y_azimuth_deg", OptionType::Number,
          "azimuth (clockwise from north) of the paper's +Y axis; +X is 90 deg clockwise from it, Z up "
          "(default: the 320 deg dip direction of the sliding plane)")
        .unit("deg").defaultValue(320.0).min(0.0).max(360.0);
    o.add("density", OptionType::Number, "particle density").unit("kg/m^3").defaultValue(2720.0).min(0.0, true);
    o.add("contact_normal_stiffness_n_per_m", OptionType::Number, "linear contact kn (paper 2e8 kN/m)")
        .unit("N/m").defaultValue(2e11).min(0.0, true);
    o.add("contact_shear_stiffness_n_per_m", OptionType::Number, "linear contact ks").unit("N/m")
        .defaultValue(2e11).min(0.0, true);
    o.add("ball_friction", OptionType::Number, "ball-ball Coulomb friction").unit("1").defaultValue(0.35).min(0.0);
    o.add("wall_friction", OptionType::Number, "ball-wall friction (slip surface and terrain)").unit("1")
        .defaultValue(0.2).min(0.0);
    o.add("wall_friction_by_surface", OptionType::Json,
          "optional map surface id (0..6, see terrain/TriMesh.hpp) -> friction overriding wall_friction")
        .nullable().defaultValue(nullptr)
        .check([](const nlohmann::json& j) -> std::string {
            if (j.is_null()) return "";
            if (!j.is_object()) return "must be a mapping of surface id to friction";
            for (auto& [k, v] : j.items()) {
                if (!v.is_number() || v.get<double>() < 0) return "friction of surface " + k + " must be >= 0";
                try {
                    const int id = std::stoi(k);
                    if (id < 0 || id >= kSurfaceIdCount)
                        return fmt::format("surface id {} is not in 0..{}", k, kSurfaceIdCount - 1);
                } catch (...) {
                    return "surface id " + k + " is not a number";
                }
            }
            return "";
        });
    o.add("velocity_weakening", OptionType::Bool,
          "ball-wall friction weakens with the slip speed U: mu(U) = mu_w + (mu_s - mu_w) / (1 + U / U_w), "
          "mu_s = wall_friction (or the surface's / the friction map's), mu_w = weak_friction, U_w = "
          "weakening_speed_m_per_s (Lucas, Mangeney & Ampuero 2014, Nature Communications 5:3417); off: Coulomb")
        .defaultValue(false);
    o.add("weak_friction", OptionType::Number,
          "mu_w of velocity weakening: the ball-wall friction at U >> U_w, 0 <= mu_w <= every surface's mu_s "
          "(with a friction map each triangle keeps its surface's ratio mu_w / mu_s)")
        .unit("1").defaultValue(0.1).min(0.0);
    o.add("weakening_speed_m_per_s", OptionType::Number,
          "U_w of velocity weakening: the slip speed at which the friction is halfway between mu_s and mu_w")
        .unit("m/s").defaultValue(4.0).min(0.0, true);
    o.add("ball_weak_friction", OptionType::Number,
          "with velocity_weakening, ball-ball contacts weaken too, from ball_friction to this mu_w; null: "
          "ball-ball stays Coulomb")
        .unit("1").nullable().defaultValue(nullptr).min(0.0);
    o.add("wall_friction_map", OptionType::Path,
          "friction that varies in space: a GeoTIFF of the friction coefficient (any grid and CRS GDAL can "
          "reproject to the DEM's; nodata = the surface's friction) or GeoJSON/GeoPackage polygons with a "
          "numeric attribute (wall_friction_map_attribute), sampled onto the wall triangles (area-weighted "
          "per triangle), overriding wall_friction and wall_friction_by_surface; the friction applied is "
          "written to friction_applied.tif on the DEM grid; null: none")
        .nullable().defaultValue(nullptr).mustExist();
    o.add("wall_friction_map_attribute", OptionType::String,
          "the polygons' friction attribute of wall_friction_map").defaultValue("friction");
    o.add("rolling_friction", OptionType::Number,
          "rolling resistance coefficient mu_r of ball-ball and ball-wall contacts (constant directional "
          "torque mu_r R* |Fn|; 0 = spheres roll freely, as in the paper's PFC3D model)")
        .unit("1").defaultValue(0.0).min(0.0);
    o.add("lock_rotation", OptionType::Bool,
          "hold every particle's angular velocity at zero (spheres slide, never roll): a diagnostic")
        .defaultValue(false);
    o.add("restitution", OptionType::Number,
          "coefficient of restitution of the viscous contact dashpots (ball-ball and ball-wall)")
        .unit("1").defaultValue(0.5).min(0.0, true).max(1.0);
    o.add("pb_radius_multiplier", OptionType::Number, "parallel bond radius multiplier lambda").unit("1")
        .defaultValue(0.5).min(0.0, true).max(1.0);
    o.add("pb_normal_stiffness_n_per_m3", OptionType::Number, "parallel bond kn_bar").unit("N/m^3")
        .defaultValue(1.6e10).min(0.0, true);
    o.add("pb_shear_stiffness_n_per_m3", OptionType::Number, "parallel bond ks_bar").unit("N/m^3")
        .defaultValue(1.6e10).min(0.0, true);
    o.add("pb_tensile_strength_pa", OptionType::Number, "parallel bond sigma_c (best fit 2 MPa)").unit("Pa")
        .defaultValue(2e6).min(0.0);
    o.add("pb_shear_strength_pa", OptionType::Number, "parallel bond tau_c").unit("Pa").defaultValue(2e6).min(0.0);
    o.add("timestep_safety", OptionType::Number, "fraction of the critical timestep").unit("1").defaultValue(0.2)
        .min(0.01).max(1.0);
    o.add("series_interval_s", OptionType::Number, "time-series sampling").unit("s").defaultValue(0.1)
        .min(0.0, true);
    o.add("snapshot_interval_s", OptionType::Number, "full-state snapshots").unit("s").defaultValue(5.0)
        .min(0.0, true);
    o.add("checkpoint_interval_s", OptionType::Number, "simulated time between checkpoints").unit("s")
        .defaultValue(5.0).min(0.0, true);
    o.add("stop_speed_m_s", OptionType::Number,
          "a part has stopped when 95 % of its particles are slower than this (the 95th-percentile speed, "
          "median-filtered over 1 s so that a knock of its deposit does not restart it)").unit("m/s").defaultValue(0.5)
        .min(0.0, true);
    o.add("stop_kinetic_fraction", OptionType::Number,
          "after the last release, stop early when kinetic energy < this x its peak (0 = never)")
        .unit("1").defaultValue(1e-4).min(0.0).max(1.0);
    o.add("stop_hold_s", OptionType::Number,
          "stop early once every part has stopped (its filtered 95th-percentile speed below stop_speed_m_s, the "
          "summary's part stop time) at least this long ago (0 = never)")
        .unit("s").defaultValue(5.0).min(0.0);
    o.add("timestep_update_interval_steps", OptionType::Integer,
          "steps between two derivations of the timestep from the state: the bonds intact and the contacts "
          "touching then (the bonds' stiffness sets it while the mass is whole, so it grows as they break); "
          "0 = the start's timestep for the whole run (about 2.8x the steps on the reduced Wenjiagou run)")
        .defaultValue(1000).min(0);
    o.add("settle_steps", OptionType::Integer,
          "steepest-descent steps that push the packed spheres out of the wall mesh before bonding")
        .defaultValue(1000).min(0);
    o.add("max_speed_m_s", OptionType::Number, "guard rail: a faster particle is an error").unit("m/s")
        .defaultValue(400.0).min(0.0, true);
    o.add("max_steps", OptionType::Integer,
          "guard rail: refuse a run whose estimated step count (settle_steps + end_time_s / timestep) is above "
          "this (the Wenjiagou main job takes about 7e5)")
        .defaultValue(20000000).min(1);
    o.add("max_lost_fraction", OptionType::Number,
          "guard rail: a run in which more than this fraction of the particles leave the simulation box fails")
        .unit("1").defaultValue(0.05).min(0.0).max(1.0);
    o.add("settle_max_move_radii", OptionType::Number,
          "guard rail: settling that moves a sphere by more than this many of its radii is an error")
        .unit("1").defaultValue(3.0).min(0.0, true);
    // Basal entrainment (dem/entrainment/EntrainmentModule.hpp).
    o.add("entrainment_growth_rate_per_m", OptionType::Number,
          "basal entrainment, off at 0: the growth rate Es of the natural exponential growth law E = Es h v "
          "(erosion depth rate = Es x flow depth x speed; McDougall & Hungr 2005, Can. Geotech. J. 42:1437; Hungr & "
          "McDougall 2009, Computers & Geosciences 35:978). A flow eroding along a path of length S grows by "
          "exp(Es S): Es = ln(V_final / V_initial) / S (Wenjiagou 27.5 -> 49 Mm^3 over 4,170 m: 1.4e-4). The eroded "
          "mass joins the particles touching the bed over each cell of the layer (momentum conserved)")
        .unit("1/m").defaultValue(0.0).min(0.0).max(0.1);
    o.add("entrainment_depth_raster", OptionType::String,
          "with entrainment: a raster (GeoTIFF or any GDAL raster, in the DEM's CRS) of the erodible bed's depth "
          "(m, vertical, >= 0; no-data = 0), sampled onto the DEM grid; empty: entrainment_depth_by_surface_m")
        .defaultValue("");
    o.add("entrainment_depth_by_surface_m", OptionType::Json,
          "with entrainment and no depth raster: surface id (0..6, see terrain/TriMesh.hpp) -> erodible depth (m) "
          "of the cells of that surface class (terrain.site's surface_ids.tif); default the valley floor (2) only, "
          "10 m (valley fills are about 5-30 m deep)")
        .defaultValue(nlohmann::json{{"2", 10.0}})
        .check([](const nlohmann::json& j) -> std::string {
            if (!j.is_object()) return "must be a mapping of surface id to depth (m)";
            for (auto& [k, v] : j.items()) {
                if (!v.is_number() || !(v.get<double>() >= 0)) return "depth of surface " + k + " must be >= 0 m";
                try {
                    const int id = std::stoi(k);
                    if (id < 0 || id >= kSurfaceIdCount)
                        return fmt::format("surface id {} is not in 0..{}", k, kSurfaceIdCount - 1);
                } catch (...) {
                    return "surface id " + k + " is not a number";
                }
            }
            return "";
        });
    o.add("entrainment_bed_density_kg_m3", OptionType::Number,
          "with entrainment: bulk density of the bed material in place (the entrained mass is this x the eroded "
          "volume)")
        .unit("kg/m^3").defaultValue(2000.0).min(100.0).max(5000.0);
    o.add("entrainment_min_speed_m_s", OptionType::Number,
          "with entrainment: no erosion in a cell where the flow's mean speed is below this (0 = no threshold)")
        .unit("m/s").defaultValue(0.0).min(0.0);
    o.add("entrainment_interval_steps", OptionType::Integer,
          "with entrainment: steps between two erosion updates (each applies the rate over the interval)")
        .defaultValue(100).min(1).max(100000);
}

std::vector<std::filesystem::path> SimulateStage::externalFiles(const Options& o) const {
    std::vector<std::filesystem::path> files;
    if (!o.isNull("wall_friction_map")) files.push_back(o.path("wall_friction_map"));
    if (o.number("entrainment_growth_rate_per_m") > 0 && !o.string("entrainment_depth_raster").empty())
        files.push_back(o.string("entrainment_depth_raster"));
    return files;
}

void SimulateStage::validate(const Options& options, Validator& v) const {
    // A release after end_time_s is allowed (a short run of the first part); the part then
    // stays fixed. All of them after the end would simulate nothing. (With the site's release
    // times, null, and for the count of the parts: checked when the run starts.)
    if (!options.isNull("release_times_s")) {
        const auto rel = options.numbers("release_times_s");
        if (*std::min_element(rel.begin(), rel.end()) >= options.number("end_time_s"))
            v.fail("release_times_s", "no part is released before end_time_s", "lower a release time or raise end_time_s");
    }
    if (options.number("snapshot_interval_s") < options.number("series_interval_s"))
        v.fail("snapshot_interval_s", "must not be shorter than series_interval_s");
    // Velocity weakening lowers friction with speed: mu_w above a surface's mu_s would raise it.
    if (options.flag("velocity_weakening")) {
        const double muW = options.number("weak_friction");
        double muS = options.number("wall_friction");
        if (const auto& by = options.raw("wall_friction_by_surface"); !by.is_null())
            for (const auto& [id, mu] : by.items()) muS = std::min(muS, mu.get<double>());
        if (muW > muS)
            v.fail("weak_friction", fmt::format("{} is above the lowest static wall friction, {} (wall_friction, "
                                                "wall_friction_by_surface)", muW, muS),
                   "use a weak friction at or below it, e.g. 0.1");
        if (!options.isNull("ball_weak_friction") && options.number("ball_weak_friction") > options.number("ball_friction"))
            v.fail("ball_weak_friction", "is above ball_friction", "use a value at or below ball_friction");
    }
}

std::string SimulateStage::configKey(const std::string& field) {
    // Engine fields (dem::ParameterError::field()) and AvalancheSettings fields (RunGuardError).
    static const std::map<std::string, std::string> keys = {
        {"particles.density", "simulate.density"},
        {"density", "simulate.density"},
        {"particles.radius", "source.particle_count (the radii of source.h5)"},
        {"timestep_safety", "simulate.timestep_safety"},
        {"timestepSafety", "simulate.timestep_safety"},
        {"contact_law.normal_stiffness_n_per_m", "simulate.contact_normal_stiffness_n_per_m"},
        {"normalStiffness", "simulate.contact_normal_stiffness_n_per_m"},
        {"contact_law.shear_stiffness_n_per_m", "simulate.contact_shear_stiffness_n_per_m"},
        {"contact_law.friction", "simulate.ball_friction / simulate.wall_friction / simulate.wall_friction_by_surface"},
        {"contact_law.rolling_friction", "simulate.rolling_friction"},
        {"contact_law.restitution", "simulate.restitution"},
        {"parallel_bond", "simulate.pb_*"},
        {"maxSettleMoveRadii", "simulate.settle_max_move_radii"},
        {"maxLostFraction", "simulate.max_lost_fraction"},
        {"entrainment.growth_rate_per_m", "simulate.entrainment_growth_rate_per_m"},
        {"entrainment.bed_density_kg_m3", "simulate.entrainment_bed_density_kg_m3"},
        {"entrainment.min_speed_m_s", "simulate.entrainment_min_speed_m_s"},
        {"entrainment.interval_steps", "simulate.entrainment_interval_steps"},
        {"entrainment.porosity", "source (the porosity of source.h5)"},
        {"entrainment.depth", "simulate.entrainment_depth_raster / simulate.entrainment_depth_by_surface_m"},
    };
    const auto it = keys.find(field);
    return it != keys.end() ? it->second : "simulate (engine parameter " + field + ")";
}

void SimulateStage::run(StageContext& ctx) const {
    try {
        runAvalanche(ctx);
    } catch (const dem::ParameterError& e) {
        throw ConfigError("", configKey(e.field()), e.message(), e.fix());
    } catch (const dem::SimulationError& e) {
        throw SimulationError(e.step(), e.time(), e.particle(), e.message());
    } catch (const dem::FileError& e) {
        throw IoError(e.file(), e.message(), e.fix());
    } catch (const RunGuardError& e) {
        throw Error("simulate: " + std::string(e.what()) + "; check " + joinedKeys(e.causes()));
    }
}

void SimulateStage::runAvalanche(StageContext& ctx) const {
    const auto wallStart = std::chrono::steady_clock::now();
    const auto sourceFile = ctx.inputDir("source") / "source.h5";
    AvalancheInputs in = readAvalancheInputs(sourceFile, ctx.inputDir("terrain.mesh") / "mesh.h5",
                                             ctx.inputDir("terrain.site") / "site.json");
    AvalancheSettings settings = avalancheSettings(ctx.options(), ctx.threads());
    // The parts 1..P of the packed source, each with its release (before any work starts).
    applyRelease(ctx.options(), in.release, in.parts, settings);
    // terrain.site's DEM grid: the erodible layer's (run/EntrainmentLayer.hpp) and the grid the
    // friction applied is written on; read once, when either needs it.
    Raster siteGrid;
    double sourceVolume = 0.0;  // bulk m^3, as the analyse stage counts it
    if (settings.entrainmentOn()) {
        std::map<int, double> byId;
        for (const auto& [id, d] : ctx.options().raw("entrainment_depth_by_surface_m").items())
            byId[std::stoi(id)] = d.get<double>();
        RunErodibleBed bed = loadErodibleBed(ctx.inputDir("terrain.site"), ctx.options().string("entrainment_depth_raster"),
                                             "simulate.entrainment_depth_raster", byId, in.source.originX,
                                             in.source.originY);
        if (!std::isfinite(in.source.porosity))
            throw IoError(sourceFile.string(), "has no root attribute 'porosity'", "rerun the source stage");
        settings.entrainment.porosity = in.source.porosity;
        settings.erodibleLayer = std::move(bed.layer);
        siteGrid = std::move(bed.grid);
        sourceVolume = sourceBulkVolume(in.source.radius, in.source.porosity);
        log::info("simulate: entrainment on (Es {:.3g} 1/m), {:.4g} m^3 of erodible bed", settings.entrainment.growthRatePerM,
                  bed.availableM3);
    }
    // Friction that varies in space (run/WallFrictionMap.hpp), written as applied.
    if (const auto& opt = ctx.options(); !opt.isNull("wall_friction_map")) {
        const FrictionMap map = FrictionMap::open(opt.path("wall_friction_map"), in.source.epsg,
                                                  opt.string("wall_friction_map_attribute"));
        if (siteGrid.cols() == 0) siteGrid = readRaster(ctx.inputDir("terrain.site") / "dem.tif");
        SampledWallFriction mu =
            sampleWallFriction(map, in.tin.mesh, in.source.originX, in.source.originY, settings, siteGrid);
        writeGeoTiff(mu.applied, ctx.output("friction_applied.tif"), tiffOptions(ctx, "wall friction coefficient applied (1)", "1"));
        settings.wallFrictionPerTriangle = std::move(mu.perTriangle);
        log::info("simulate: wall friction from {} on {} triangles", map.path().string(), in.tin.mesh.triangles.size());
    }
    AvalancheRun run(std::move(in.source),
                     dem::WallMesh{std::move(in.tin.mesh.vertices), std::move(in.tin.mesh.triangles),
                                   std::move(in.tin.mesh.surfaceIds)},
                     Polyline(std::move(in.path)), std::move(settings));
    const bool resuming = AvalancheRun::hasCheckpoint(ctx.scratchDir());
    if (!resuming) refuseEndlessRun(run, ctx.options().integer("max_steps"));
    // On resume the checkpoint holds the settled state.
    const SettleReport settled = resuming ? SettleReport{} : run.settle();
    run.start(ctx.scratchDir());
    ctx.progress().begin("simulating", run.settings().endTime, "s simulated");
    run.run([&](double t) { ctx.progress().update(t); });
    ctx.progress().end();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();

    writeSimulationFile(ctx.output("simulation.h5"), run.toFile(), ctx.provenance());
    if (const dem::EntrainmentModule* mod = run.entrainment()) {
        writeGeoTiff(layerRaster(mod->erodedDepth(), siteGrid), ctx.output("erosion_depth.tif"),
                     tiffOptions(ctx, "erosion depth (m)", "m"));
        ctx.summary()["entrained_volume_m3"] = mod->entrainedVolume();
    }
    nlohmann::json summary = runSummaryJson(run, settled, in.release, wall, sourceVolume);
    summary["provenance"] = ctx.provenance().toJson();
    writeFileAtomic(ctx.output("summary.json"), summary.dump(2));
    for (const char* k : {"peak_speed_m_s", "peak_speed_time_s", "bonds_broken_fraction_20s", "particles_lost",
                          "wall_time_s", "part_stop_time_s"})
        ctx.summary()[k] = summary[k];
}

}  // namespace rockslide
