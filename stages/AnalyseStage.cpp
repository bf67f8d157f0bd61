#include "stages/AnalyseStage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/JsonNumber.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "analysis/DepositAnalysis.hpp"
#include "analysis/PointSamples.hpp"
#include "analysis/ObservationComparison.hpp"
#include "diagnosis/MassAlongPath.hpp"
#include "diagnosis/Observation.hpp"
#include "diagnosis/PathFrame.hpp"
#include "diagnosis/ScalarComparison.hpp"
#include "ensemble/Sweep.hpp"
#include "run/SimulationFile.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteData.hpp"
#include "terrain/SiteRelease.hpp"

namespace rockslide {

namespace fs = std::filesystem;

namespace {

bool isVectorFile(const fs::path& p) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext == ".geojson" || ext == ".json";
}

nlohmann::json readJson(const fs::path& file) { return readJsonFile(file); }

std::pair<double, double> xy(const nlohmann::json& a, const std::string& file,
                             const std::string& key) {
    if (!a.is_array() || a.size() < 2 || !a[0].is_number() || !a[1].is_number())
        throw IoError(file, key + " must be [x, y] (CRS coordinates)");
    return {a[0].get<double>(), a[1].get<double>()};
}

void writeTif(const Raster& r, const fs::path& path, const StageContext& ctx,
              const std::string& description, const std::string& unit) {
    GeoTiffOptions o;
    o.type = RasterType::Float32;
    o.metadata = ctx.provenance().attributes();
    o.bandDescription = description;
    o.unit = unit;
    writeGeoTiff(r, path, o);
}

std::vector<float> asFloats(const std::vector<double>& v) {
    return {v.begin(), v.end()};
}

}  // namespace

std::string AnalyseStage::summary() const {
    return "deposit thickness, post-event DEM, outline, max velocity/thickness, run-out metrics, "
           "profiles, "
           "velocity fields, comparison with an observation";
}

void AnalyseStage::declareOptions(OptionSet& o) const {
    o.add("toe_thickness_m", OptionType::Number,
          "a deposit cell counts for the toe (farthest deposit point) from this bulk thickness")
        .unit("m")
        .defaultValue(1.0)
        .min(0, true);
    o.add("min_patch_volume_fraction", OptionType::Number,
          "deposit patches (8-connected) holding less than this fraction of the deposit volume are "
          "ignored for "
          "the toe (stray particles)")
        .unit("1")
        .defaultValue(0.01)
        .min(0)
        .max(1);
    o.add("area_thickness_m", OptionType::Number,
          "cells at least this thick count for the deposit area")
        .unit("m")
        .defaultValue(0.5)
        .min(0, true);
    o.add("outline_thickness_m", OptionType::Number,
          "the deposit outline encloses cells at least this thick")
        .unit("m")
        .defaultValue(0.5)
        .min(0, true);
    o.add("runout_quantiles", OptionType::NumberList,
          "mass fractions for the mass-quantile run-outs reported beside the toe run-out")
        .unit("1")
        .defaultValue(nlohmann::json::array({0.5, 0.9, 0.95, 0.99}));
    o.add("duration_speed_m_s", OptionType::Number,
          "the event's duration ends once the mean particle speed stays below this (the parts' stop "
          "times are simulate's, with simulate.stop_speed_m_s)")
        .unit("m/s")
        .defaultValue(1.0)
        .min(0, true);
    o.add("profile_spacing_m", OptionType::Number,
          "sampling step along the profiles (0: half a cell)")
        .unit("m")
        .defaultValue(0.0)
        .min(0);
    o.add("profiles", OptionType::Json,
          "cross-section lines [{name, from: [x, y], to: [x, y]}] in the DEM's CRS; null: "
          "site.json's profiles")
        .nullable()
        .defaultValue(nullptr)
        .check([](const nlohmann::json& j) -> std::string {
            if (j.is_null()) return "";
            try {
                profileLinesFromJson(j, "analyse.profiles");
            } catch (const std::exception& e) {
                return e.what();
            }
            return "";
        });
    o.add("particle_speeds", OptionType::Bool,
          "also write every particle's speed per snapshot to velocity_fields.h5")
        .defaultValue(true);
    o.add("observation", OptionType::Path,
          "observed deposit: a thickness raster (GeoTIFF, any grid in the DEM's CRS), an outline "
          "(GeoJSON polygons) or an observation folder (deposit_thickness.tif in any CRS, "
          "deposit_outline.geojson, observation.yaml: docs/observation.md); null: no comparison")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("observation_threshold_m", OptionType::Number,
          "observed cells count as deposit from this thickness")
        .unit("m")
        .defaultValue(0.5)
        .min(0, true);
    o.add("comparison_threshold_m", OptionType::Number,
          "simulated cells count as deposit from this thickness")
        .unit("m")
        .defaultValue(0.5)
        .min(0, true);
    o.add("negative_domain", OptionType::String,
          "domain for true negatives: the whole grid, or a multiple of the observed area "
          "(r.avaflow: 5x)")
        .defaultValue("grid")
        .choices({"grid", "multiple_of_observed"});
    o.add("negative_domain_multiple", OptionType::Number,
          "k for negative_domain = multiple_of_observed")
        .unit("1")
        .defaultValue(5.0)
        .min(1);
}

std::vector<std::string> AnalyseStage::inputs(const Options&) const {
    return {"simulate", "source", "terrain.ingest", "terrain.site"};
}

void AnalyseStage::validate(const Options& o, Validator& v) const {
    for (double q : o.numbers("runout_quantiles"))
        if (!(q > 0 && q <= 1))
            v.fail("runout_quantiles", fmt::format("{} is not in (0, 1]", q), "e.g. [0.5, 0.95]");
    if (o.number("outline_thickness_m") > o.number("toe_thickness_m") * 100)
        v.fail("outline_thickness_m", "is far above toe_thickness_m", "use similar thresholds");
    // An observation folder's files and observation.yaml are checked here, before anything runs
    // (its raster is read onto the DEM grid in run()).
    if (!o.isNull("observation") && fs::is_directory(o.path("observation"))) {
        try {
            Observation::inspect(o.path("observation"));
        } catch (const Error& e) {
            v.fail("observation", e.what(), "docs/observation.md");
        }
    }
}

std::vector<fs::path> AnalyseStage::externalFiles(const Options& o) const {
    if (o.isNull("observation")) return {};
    if (fs::is_directory(o.path("observation"))) return Observation::files(o.path("observation"));
    return {o.path("observation")};
}

namespace {
// A Table 4-style line for this run alone (table4.md / table4.csv), beside the paper's row for the
// same wall friction where Table 4 has one and the field values: what `rockslide sweep` writes for
// every variant.
void writeSingleRunTable(StageContext& ctx, const nlohmann::json& metrics) {
    // Table 4's wall-friction rows (m): the paper's reference values, not results of ours.
    const std::vector<std::array<double, 3>> paperRows = {
        {0.1, 4547, 1473}, {0.2, 4175, 1362}, {0.3, 3708, 1346}, {0.4, 3634, 1341}};
    // The runner writes simulate's manifest; a simulate folder made by hand (tests) may lack it.
    const auto manifestFile = ctx.inputDir("simulate") / "stage.json";
    const auto manifest = std::filesystem::exists(manifestFile)
                              ? nlohmann::json::parse(readFile(manifestFile))
                              : nlohmann::json::object();
    const double friction = manifest.contains("options")
                                ? manifest["options"].value("wall_friction", std::nan(""))
                                : std::nan("");
    SweepRow row;
    row.parameter = "wall friction (this run)";
    row.runName = ctx.provenance().stage;
    row.value = row.displayValue = friction;
    row.runout = metrics.value("path_runout_m", std::nan(""));
    row.fallHeight = metrics.value("path_fall_height_m", std::nan(""));
    row.paperRunout = row.paperFallHeight = std::nan("");
    // The paper's and the field's numbers belong to Wenjiagou only (not to the test chute).
    const auto siteFile = ctx.inputDir("terrain.site") / "site.json";
    const bool wenjiagou = std::filesystem::exists(siteFile) &&
                           nlohmann::json::parse(readFile(siteFile)).value("kind", "") == "wenjiagou";
    for (const auto& r : paperRows)
        if (wenjiagou && std::fabs(r[0] - friction) < 1e-9) {
            row.paperRunout = r[1];
            row.paperFallHeight = r[2];
        }
    row.wallTime = manifest.value("seconds", std::nan(""));
    SweepResult result;
    result.rows.push_back(row);
    result.fieldRunout = wenjiagou ? 4170 : std::nan("");
    result.fieldFallHeight = wenjiagou ? 1360 : std::nan("");
    result.runoutField = "path_runout_m";
    result.fallHeightField = "path_fall_height_m";
    writeSweep(result, ctx.outputDir());
}
}  // namespace

void AnalyseStage::run(StageContext& ctx) const {
    const Options& opt = ctx.options();
    const fs::path simFile = ctx.inputDir("simulate") / "simulation.h5";
    const fs::path sourceFile = ctx.inputDir("source") / "source.h5";
    const fs::path demFile = ctx.inputDir("terrain.ingest") / "dem.tif";
    const fs::path siteDir = ctx.inputDir("terrain.site");
    const fs::path siteFile = siteDir / "site.json";

    AnalysisInputs in;
    ctx.progress().begin("analyse", 6, "steps");
    in.dem = readRaster(demFile);
    // An observation folder is read first: a bad raster or outline fails before any work.
    std::optional<Observation> observationFolder;
    if (!opt.isNull("observation") && fs::is_directory(opt.path("observation")))
        observationFolder = Observation::read(opt.path("observation"), in.dem);
    if (fs::exists(siteDir / "source_thickness.tif"))
        in.sourceThickness = resampleOnto(readRaster(siteDir / "source_thickness.tif"), in.dem);
    ctx.progress().update(1);
    {
        const Hdf5File src(sourceFile, Hdf5File::Mode::ReadOnly);
        if (!src.hasAttribute("/", "porosity"))
            throw IoError(sourceFile.string(), "has no root attribute 'porosity'",
                          "re-run the source stage");
        in.porosity = src.numberAttribute("/", "porosity");
    }
    ctx.progress().update(2);
    {
        SimulationFile sim = readSimulationFile(simFile);
        in.originX = sim.originX;
        in.originY = sim.originY;
        in.epsg = sim.epsg != 0 ? sim.epsg : in.dem.epsg();
        in.radii = std::move(sim.radius);
        in.part = std::move(sim.part);
        in.snapshotTime = std::move(sim.snapshotTime);
        in.snapshotPosition = std::move(sim.snapshotPosition);
        in.snapshotVelocity = std::move(sim.snapshotVelocity);
        in.snapshotVolumeFactor = std::move(sim.snapshotVolumeFactor);
        in.series.time = std::move(sim.seriesTime);
        in.series.maxSpeed = std::move(sim.maxSpeed);
        in.series.meanSpeed = std::move(sim.meanSpeed);
        in.series.frontPosition = std::move(sim.frontPosition);
        in.series.partSpeedP95 = std::move(sim.partSpeedP95);
        in.series.partReleaseTime = std::move(sim.partReleaseTime);
        in.series.stopSpeed = sim.stopSpeed;
        in.series.monitorPart = std::move(sim.monitorPart);
        in.series.monitorVelocity = std::move(sim.monitorVelocity);
    }
    ctx.progress().update(3);
    const nlohmann::json site = readJson(siteFile);
    for (const auto& p : siteReleaseFromJson(site, siteFile.string())) in.series.partNames.push_back(p.name);
    if (site.contains("crown") && site["crown"].is_array() && site["crown"].size() >= 3) {
        in.hasCrown = true;
        std::tie(in.crownX, in.crownY) = xy(site["crown"], siteFile.string(), "crown");
        in.crownZ = site["crown"][2].get<double>();
    }
    const SitePath sitePath = sitePathFromJson(site, siteFile.string());
    in.path = sitePath.points;
    if (!opt.isNull("profiles"))
        in.profiles = profileLinesFromJson(opt.raw("profiles"), "analyse.profiles");
    else if (site.contains("profiles"))
        in.profiles = profileLinesFromJson(site["profiles"], siteFile.string());
    ctx.progress().update(4);

    AnalysisOptions ao;
    ao.runout.toeThickness = opt.number("toe_thickness_m");
    ao.runout.minPatchVolumeFraction = opt.number("min_patch_volume_fraction");
    ao.runout.areaThickness = opt.number("area_thickness_m");
    ao.runout.quantiles = opt.numbers("runout_quantiles");
    ao.outlineThickness = opt.number("outline_thickness_m");
    ao.durationSpeed = opt.number("duration_speed_m_s");
    ao.profileSpacing = opt.number("profile_spacing_m");
    const AnalysisProducts p = analyseDeposit(in, ao);
    ctx.progress().update(5, "deposit and metrics computed");
    if (p.budget.particlesOffGrid > 0)
        log::warn(
            "[analyse] {} particles ended outside the DEM; their volume is not in the deposit",
            p.budget.particlesOffGrid);

    // Rasters.
    writeTif(p.depositThickness, ctx.output("deposit_thickness.tif"), ctx,
             "deposit bulk thickness (m)", "m");
    writeTif(p.postEventDem, ctx.output("post_event_dem.tif"), ctx,
             "post-event surface elevation (m)", "m");
    writeTif(p.preEventSurface, ctx.output("pre_event_surface.tif"), ctx,
             "pre-event surface elevation (m)", "m");
    writeTif(p.maxThickness, ctx.output("max_thickness.tif"), ctx,
             "maximum flow thickness over the run (m)", "m");
    writeTif(p.maxVelocity, ctx.output("max_velocity.tif"), ctx,
             "maximum flow speed over the run (m/s)", "m/s");

    nlohmann::json outline = toGeoJson(p.outline, in.epsg, {{"threshold_m", ao.outlineThickness}});
    outline["provenance"] = ctx.provenance().toJson();
    writeFileAtomic(ctx.output("deposit_outline.geojson"), outline.dump() + "\n");

    nlohmann::json metrics = p.metrics(ao);
    // Where the field reconstruction's toe lies along the path (the polyline runs on past it, so
    // path_runout_m may exceed it): 4170 m on the Wenjiagou reconstruction.
    if (!sitePath.points.empty()) metrics["path_field_toe_chainage_m"] = sitePath.fieldToeChainage();
    metrics["provenance"] = ctx.provenance().toJson();

    // The site's monitoring points (terrain.site.points): the flow at each, and its speed history.
    const std::vector<SitePoint> sitePoints = sitePointsFromJson(site, siteFile.string());
    if (!sitePoints.empty()) {
        std::vector<PointSample> samples;
        metrics["points"] = nlohmann::json::array();
        for (const SitePoint& pt : sitePoints) {
            samples.push_back(samplePoint(pt.at[0], pt.at[1], p.maxVelocity, p.speedFields, in.snapshotTime,
                                          ao.durationSpeed, &p.depositThickness));
            const PointSample& s = samples.back();
            metrics["points"].push_back({{"name", pt.name},
                                         {"x", pt.at[0]},
                                         {"y", pt.at[1]},
                                         {"arrival_s", numberOrNull(s.arrivalS)},
                                         {"max_speed_m_s", numberOrNull(s.maxSpeedMS)},
                                         {"deposit_thickness_m", numberOrNull(s.depositThicknessM)}});
        }
        metrics["points_arrival_speed_m_s"] = ao.durationSpeed;
        // One column per point: the speed (m/s) in its DEM cell at each snapshot.
        std::string csv = "time_s";
        for (const SitePoint& pt : sitePoints) csv += ",\"" + pt.name + " speed_m_s\"";
        csv += "\n";
        for (std::size_t k = 0; k < in.snapshotTime.size(); ++k) {
            csv += fmt::format("{:.6g}", in.snapshotTime[k]);
            for (const PointSample& s : samples)
                csv += k < s.speedMS.size() ? fmt::format(",{:.6g}", s.speedMS[k]) : std::string(",");
            csv += "\n";
        }
        writeFileAtomic(ctx.output("point_series.csv"), csv);
    }

    // Comparison with an observation.
    if (!opt.isNull("observation")) {
        const fs::path obsFile = opt.path("observation");
        ComparisonOptions co;
        co.simulatedThreshold = opt.number("comparison_threshold_m");
        co.observedThreshold = opt.number("observation_threshold_m");
        co.domain = opt.string("negative_domain") == "grid" ? NegativeDomain::Grid
                                                            : NegativeDomain::MultipleOfObserved;
        co.domainMultiple = opt.number("negative_domain_multiple");
        co.hasCrown = true;
        co.crownX = p.runout.crownX;
        co.crownY = p.runout.crownY;
        ComparisonResult c;
        bool scored = true;  // false: a folder of scalars and statements only, no map to score
        const auto writeResidual = [&] {
            writeTif(c.residual, ctx.output("residual_thickness.tif"), ctx,
                     "simulated minus observed deposit thickness (m)", "m");
        };
        if (observationFolder) {
            if (observationFolder->hasThickness()) {
                c = compareWithThickness(p.depositThickness, observationFolder->deposit(), co);
                writeResidual();
            } else if (observationFolder->hasOutline()) {
                c = compareWithOutline(p.depositThickness, observationFolder->outline(), co);
            } else {
                scored = false;
            }
        } else if (isVectorFile(obsFile)) {
            c = compareWithOutline(p.depositThickness,
                                   polygonsFromGeoJson(readJson(obsFile), obsFile.string()), co);
        } else {
            c = compareWithThickness(p.depositThickness, readRaster(obsFile), co);
            writeResidual();
        }
        if (scored) {
            GeoTiffOptions classes;
            classes.type = RasterType::Byte;
            classes.nodata = 255;
            classes.metadata = ctx.provenance().attributes();
            classes.bandDescription =
                "1 true positive, 2 false positive (simulated only), 3 false negative (observed only), 0 neither";
            classes.unit = "1";
            writeGeoTiff(c.classes, ctx.output("confusion_classes.tif"), classes);
        }
        nlohmann::json cj = scored ? c.toJson(co) : nlohmann::json::object();
        cj["observation"] = obsFile.string();
        nlohmann::json mc = nlohmann::json::object();
        if (scored)
            mc = {{"csi", cj["csi"]}, {"hss", cj["hss"]}, {"d2pc", cj["d2pc"]}, {"foc", cj["foc"]}, {"spi", cj["spi"]}};
        if (observationFolder) {
            const nlohmann::json scalars = toJson(compareScalars(*observationFolder, metrics));
            cj["scalars"] = scalars;
            mc["scalars"] = scalars;
            if (!observationFolder->points().empty()) {
                // Arrival: the first snapshot with debris moving at duration_speed_m_s or faster in
                // the point's cell.
                cj["points"] = comparePoints(*observationFolder, p.maxVelocity, p.speedFields,
                                             in.snapshotTime, ao.durationSpeed);
                cj["points_arrival_speed_m_s"] = ao.durationSpeed;
                mc["points"] = cj["points"];
            }
        }
        // In the path's frame (chainage from the path's first vertex, the crown): the volume along
        // s against the observed raster's, and the field statements of mass beyond a chainage.
        if (observationFolder && sitePath.points.size() >= 2) {
            const PathFrame frame(sitePath.points);
            const Raster chainage = frame.chainage(p.depositThickness), offset = frame.offset(p.depositThickness);
            const PathSamples simulated = samplesAlongPath(p.depositThickness, chainage, offset);
            std::optional<PathSamples> observed;
            if (observationFolder->hasThickness()) {
                observed = samplesAlongPath(observationFolder->deposit(), chainage, offset);
                cj["along_path"] = compareAlongPath(observationFolder->deposit(), p.depositThickness, frame).toJson();
                mc["earth_movers_distance_m"] = cj["along_path"]["earth_movers_distance_m"];
            }
            if (!observationFolder->massBeyond().empty()) {
                cj["mass_beyond"] = checkMassBeyond(*observationFolder, simulated, observed ? &*observed : nullptr);
                mc["mass_beyond"] = cj["mass_beyond"];
            }
        } else if (observationFolder && !observationFolder->massBeyond().empty()) {
            log::warn("[analyse] {}: mass_beyond needs the site path (site.json's path); not checked",
                      obsFile.string());
        }
        cj["provenance"] = ctx.provenance().toJson();
        writeFileAtomic(ctx.output("comparison.json"), cj.dump(2) + "\n");
        metrics["comparison"] = mc;
        if (scored) {
            ctx.summary()["csi"] = cj["csi"];
            ctx.summary()["spi"] = cj["spi"];
        }
    }
    writeFileAtomic(ctx.output("metrics.json"), metrics.dump(2) + "\n");

    // Profiles: CSV and HDF5.
    writeFileAtomic(ctx.output("profiles.csv"), profilesCsv(p.profiles));
    {
        Hdf5File h(ctx.output("profiles.h5"), Hdf5File::Mode::Create);
        h.stampProvenance(ctx.provenance());
        h.setAttribute("/", "epsg", static_cast<std::int64_t>(in.epsg));
        h.setAttribute("/", "count", static_cast<std::int64_t>(p.profiles.size()));
        h.createGroup("/profiles");
        for (std::size_t k = 0; k < p.profiles.size(); ++k) {
            const Profile& pr = p.profiles[k];
            const std::string g = fmt::format("/profiles/{:02d}", k + 1);
            h.createGroup(g);
            h.setAttribute(g, "name", pr.line.name);
            h.setAttribute(g, "from_x", pr.line.from[0]);
            h.setAttribute(g, "from_y", pr.line.from[1]);
            h.setAttribute(g, "to_x", pr.line.to[0]);
            h.setAttribute(g, "to_y", pr.line.to[1]);
            h.write(g + "/distance", pr.distance, "m", "distance of each sample from the line's start");
            h.write(g + "/x", pr.x, "m", "easting of each sample (CRS)");
            h.write(g + "/y", pr.y, "m", "northing of each sample (CRS)");
            h.write(g + "/pre_event", pr.pre, "m",
                    "pre-event surface elevation (sliding surface plus source); NaN off the grid");
            h.write(g + "/post_event", pr.post, "m",
                    "post-event surface elevation (sliding surface plus deposit); NaN off the grid");
        }
    }
    // Velocity fields: gridded volume-weighted speed per snapshot (rows x cols, row 0 north, the
    // DEM grid) and, optionally, every particle's speed.
    {
        Hdf5File h(ctx.output("velocity_fields.h5"), Hdf5File::Mode::Create);
        h.stampProvenance(ctx.provenance());
        h.setAttribute("/", "origin_x", in.originX);
        h.setAttribute("/", "origin_y", in.originY);
        h.setAttribute("/", "epsg", static_cast<std::int64_t>(in.epsg));
        h.setAttribute("/", "grid_west", in.dem.originX());
        h.setAttribute("/", "grid_north", in.dem.originY());
        h.setAttribute("/", "cell_size", in.dem.cellSize());
        h.write("/time", in.snapshotTime, "s", "simulated time of each snapshot");
        std::vector<float> grid;
        grid.reserve(p.speedFields.size() * in.dem.data().size());
        for (const auto& f : p.speedFields)
            grid.insert(grid.end(), f.data().begin(), f.data().end());
        h.write("/grid/speed", grid, "m/s",
                "volume-weighted mean particle speed per DEM cell at each snapshot (row 0 north); 0 where none",
                {p.speedFields.size(), static_cast<std::uint64_t>(in.dem.rows()),
                 static_cast<std::uint64_t>(in.dem.cols())});
        if (opt.flag("particle_speeds")) {
            h.write("/particles/speed", asFloats(p.particleSpeed), "m/s", "every particle's speed at each snapshot",
                    {in.snapshotTime.size(), static_cast<std::uint64_t>(in.radii.size())});
            h.write("/particles/part", in.part, "1",
                    "source part of each particle, 1..P (site.json's release.parts; Wenjiagou 1 = I, 2 = II, 3 = III)");
        }
    }

    writeSingleRunTable(ctx, metrics);

    ctx.summary()["runout_m"] = p.runout.runout;
    ctx.summary()["fall_height_m"] = p.runout.fallHeight;
    ctx.summary()["path_runout_m"] = metrics["path_runout_m"];
    ctx.summary()["deposit_area_m2"] = p.runout.depositArea;
    ctx.summary()["deposit_volume_m3"] = p.runout.depositVolume;
    ctx.summary()["peak_speed_m_s"] = p.motion.peakSpeed;
    ctx.progress().end();
}

}  // namespace rockslide
