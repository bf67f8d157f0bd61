#include "stages/TerrainSiteStage.hpp"

#include <functional>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "terrain/ChuteSite.hpp"
#include "terrain/UserSite.hpp"
#include "terrain/WenjiagouSite.hpp"

namespace rockslide {

namespace {

// The files a vector file is made of: a Shapefile's .shp has its .dbf, .shx, .prj (and .cpg)
// beside it, which hold its attributes, index and CRS.
void addVectorFiles(std::vector<std::filesystem::path>& out, const std::filesystem::path& file) {
    out.push_back(file);
    std::string ext = file.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".shp") return;
    for (const char* side : {".dbf", ".shx", ".prj", ".cpg"}) {
        std::filesystem::path p = file;
        p.replace_extension(side);
        std::error_code ec;
        if (std::filesystem::exists(p, ec)) out.push_back(p);
    }
}

UserSiteSpec userSiteSpec(const Options& o) {
    UserSiteSpec s;
    s.dem = o.path("dem");
    s.ingest.sourceEpsg = static_cast<int>(o.integer("dem_epsg"));
    s.ingest.targetEpsg = static_cast<int>(o.integer("target_epsg"));
    if (!o.isNull("resolution_m")) s.ingest.resolutionM = o.number("resolution_m");
    if (!o.isNull("domain")) {
        const auto d = o.numbers("domain");
        s.ingest.domain = std::array<double, 4>{d[0], d[1], d[2], d[3]};
    }
    s.release = o.path("release");
    s.releaseLayer = o.string("release_layer");
    s.partField = o.string("part_field");
    if (!o.isNull("thickness")) s.thicknessRaster = o.path("thickness");
    if (!o.isNull("thickness_m")) s.uniformThicknessM = o.number("thickness_m");
    if (!o.isNull("slip_surface")) s.slipSurface = o.path("slip_surface");
    if (!o.isNull("path")) s.path = o.path("path");
    if (!o.isNull("profiles")) s.profiles = o.path("profiles");
    if (!o.isNull("points")) s.points = o.path("points");
    if (!o.isNull("release_times_s")) s.releaseTimesS = o.numbers("release_times_s");
    if (!o.isNull("initial_velocities_m_s"))
        for (const auto& v : o.raw("initial_velocities_m_s"))
            s.initialVelocities.push_back({v[0].get<double>(), v[1].get<double>(), v[2].get<double>()});
    return s;
}

}  // namespace

std::string TerrainSiteStage::name() const { return "terrain.site"; }
std::string TerrainSiteStage::summary() const {
    return "the site: your landslide from GIS files (DEM, release polygons, thickness, path), or a bundled "
           "one (the Wenjiagou reconstruction, a tiny test chute)";
}

void TerrainSiteStage::declareOptions(OptionSet& o) const {
    o.add("kind", OptionType::String,
          "files = your landslide from the GIS files below; wenjiagou / chute = a bundled, generated site")
        .choices({"files", "wenjiagou", "chute"})
        .defaultValue("wenjiagou");
    o.add("resolution_m", OptionType::Number,
          "cell size; null = the kind's own (30 m Wenjiagou, 10 m chute; files: the DEM's, or GDAL's suggestion "
          "when it is reprojected)")
        .unit("m")
        .min(1.0)
        .max(200.0)
        .nullable()
        .defaultValue(nullptr);
    o.add("seed", OptionType::Integer, "seed of the background relief (away from the path and source; wenjiagou)")
        .min(0)
        .max(4294967295.0)
        .defaultValue(1);
    o.add("relief_amplitude_m", OptionType::Number, "amplitude of the seeded background relief (wenjiagou)")
        .unit("m")
        .min(0.0)
        .max(200.0)
        .defaultValue(50.0);
    // kind: files
    o.add("dem", OptionType::Path,
          "files: the DEM the flow runs on (any GDAL raster and CRS; geographic or rotated grids are reprojected, "
          "edge nodata cropped, small holes filled)")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("dem_epsg", OptionType::Integer, "files: the CRS to assume for a DEM file that has none (0: refuse such files)")
        .min(0)
        .max(999999)
        .defaultValue(0);
    o.add("target_epsg", OptionType::Integer,
          "files: the site's CRS; 0 keeps the DEM's projected metric CRS (a geographic DEM goes to its UTM zone)")
        .min(0)
        .max(999999)
        .defaultValue(0);
    o.add("domain", OptionType::NumberList, "files: crop the DEM to [xmin, ymin, xmax, ymax] in the site's CRS; null = all of it")
        .unit("m")
        .listSize(4, 4)
        .nullable()
        .defaultValue(nullptr);
    o.add("release", OptionType::Path,
          "files: the release area: polygons (GeoJSON, GeoPackage, Shapefile; any CRS), one per part, with optional "
          "attributes part, name, release_time_s, vx_m_s, vy_m_s, vz_m_s")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("release_layer", OptionType::String, "files: the release file's layer (\"\" = its first)").defaultValue("");
    o.add("part_field", OptionType::String,
          "files: the attribute naming each polygon's part (parts in ascending order of it); a file without it: one "
          "part per polygon, in file order")
        .defaultValue("part");
    o.add("thickness", OptionType::Path,
          "files: a raster of the release's vertical thickness on top of the DEM (any grid and CRS; area-weighted "
          "onto the DEM's cells)")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("thickness_m", OptionType::Number, "files: a uniform vertical release thickness on top of the DEM")
        .unit("m")
        .min(0.0, true)
        .nullable()
        .defaultValue(nullptr);
    o.add("slip_surface", OptionType::Path,
          "files: a raster of the slip surface's elevation under a pre-event DEM: the thickness is DEM - slip "
          "surface inside the release, and the flow runs on the slip surface there")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("path", OptionType::Path,
          "files: the flow path, one polyline from the release down the valley (along-path run-out, the diagnosis's "
          "chainage); null = derived from the DEM (steepest descent on the pit-filled DEM), written to inputs/path.geojson")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("profiles", OptionType::Path,
          "files: cross-section lines (each from its first to its last vertex; attribute name); null = three "
          "sections across the path at 1/4, 1/2 and 3/4 of its length")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("points", OptionType::Path,
          "files: monitoring points (Point features, attribute name; any CRS): analyse reports the flow's arrival, "
          "peak speed, deposit thickness and speed history at each; null = none")
        .nullable()
        .defaultValue(nullptr)
        .mustExist();
    o.add("release_times_s", OptionType::NumberList,
          "files: release time per part (null = the release_time_s attribute, else 0)")
        .unit("s")
        .nullable()
        .defaultValue(nullptr);
    o.add("initial_velocities_m_s", OptionType::Json,
          "files: velocity at release per part, [[east, north, up], ...] (null = the vx/vy/vz_m_s attributes, else at rest)")
        .nullable()
        .defaultValue(nullptr);
}

std::vector<std::string> TerrainSiteStage::inputs(const Options&) const { return {}; }

void TerrainSiteStage::validate(const Options& o, Validator& v) const {
    const bool files = o.string("kind") == "files";
    const char* fileKeys[] = {"dem", "release", "thickness", "thickness_m", "slip_surface", "path", "profiles",
                              "points", "release_times_s", "initial_velocities_m_s", "domain"};
    if (!files) {
        for (const char* k : fileKeys)
            if (!o.isNull(k))
                v.fail(k, fmt::format("is for kind: files, and kind is {}", o.string("kind")),
                       "set kind: files for your own landslide, or remove " + std::string(k));
        return;
    }
    if (o.isNull("dem")) v.fail("dem", "kind: files needs the DEM", "give dem: your_dem.tif");
    if (o.isNull("release")) v.fail("release", "kind: files needs the release polygons", "give release: release.gpkg");
    const int thick = !o.isNull("thickness") + !o.isNull("thickness_m") + !o.isNull("slip_surface");
    if (thick != 1)
        v.fail(thick == 0 ? "thickness" : "thickness_m",
               thick == 0 ? "kind: files needs the release thickness"
                          : "give only one of thickness, thickness_m and slip_surface",
               "give one of thickness (a raster), thickness_m (uniform) or slip_surface (a raster under a pre-event DEM)");
    if (!o.isNull("domain")) {
        const auto d = o.numbers("domain");
        if (!(d[0] < d[2] && d[1] < d[3]))
            v.fail("domain", "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax", "swap the corners");
    }
    if (!o.isNull("initial_velocities_m_s")) {
        const auto& j = o.raw("initial_velocities_m_s");
        bool ok = j.is_array();
        if (ok)
            for (const auto& e : j) ok = ok && e.is_array() && e.size() == 3 && e[0].is_number() && e[1].is_number() && e[2].is_number();
        if (!ok) v.fail("initial_velocities_m_s", "must be a list of [east, north, up] (m/s), one per part", "e.g. [[0, 0, 0], [1.5, -0.5, 0]]");
    }
    if (!o.isNull("release_times_s"))
        for (double t : o.numbers("release_times_s"))
            if (!(t >= 0)) v.fail("release_times_s", "release times must be >= 0");
}

std::vector<std::filesystem::path> TerrainSiteStage::externalFiles(const Options& o) const {
    std::vector<std::filesystem::path> out;
    if (o.string("kind") != "files") return out;
    for (const char* k : {"dem", "thickness", "slip_surface"})
        if (!o.isNull(k)) out.push_back(o.path(k));
    for (const char* k : {"release", "path", "profiles", "points"})
        if (!o.isNull(k)) addVectorFiles(out, o.path(k));
    return out;
}

void TerrainSiteStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    SiteData site;
    nlohmann::json report;
    const std::string kind = o.string("kind");
    const std::filesystem::path inputs = ctx.outputDir() / "inputs";
    std::filesystem::create_directories(inputs);
    if (kind == "files") {
        site = buildUserSite(userSiteSpec(o), &report);
        log::info("terrain.site: {} part(s), {:.4g} m3 on {} x {} cells of {:g} m (EPSG:{}); path {}", site.sourceParts.size(),
                  report.value("volume_m3", 0.0), site.dem.cols(), site.dem.rows(), site.dem.cellSize(), site.epsg,
                  report.value("path", std::string()));
    } else {
        // A bundled site goes the same way as a user's: its generator writes the GIS files a user
        // would give (inputs/), and the site is read back from them by buildUserSite. What the
        // files do not carry comes from the generator: the surface classes, the crown, the
        // field toe and the generator's parameters and measured constraints.
        SiteData generated;
        if (kind == "chute") {
            ChuteParams p;
            if (!o.isNull("resolution_m")) p.resolutionM = o.number("resolution_m");
            generated = ChuteSite(p).generate();
        } else {
            WenjiagouParams p;
            if (!o.isNull("resolution_m")) p.resolutionM = o.number("resolution_m");
            p.seed = static_cast<unsigned>(o.integer("seed"));
            p.reliefAmplitudeM = o.number("relief_amplitude_m");
            generated = WenjiagouSite(p).generate();
        }
        writeSiteInputs(generated, inputs, ctx.provenance().attributes());
        UserSiteSpec spec;
        spec.dem = inputs / "dem.tif";
        spec.release = inputs / "release.geojson";
        spec.thicknessRaster = inputs / "release_thickness.tif";
        if (!generated.path.empty()) spec.path = inputs / "path.geojson";
        if (!generated.profiles.empty()) spec.profiles = inputs / "profiles.geojson";
        if (!generated.points.empty()) spec.points = inputs / "points.geojson";
        site = buildUserSite(spec, &report);
        if (site.parts.data() != generated.parts.data() || site.sourceParts.size() != generated.sourceParts.size())
            throw Error(fmt::format("terrain.site ({}): the site's GIS files read back to other source parts than "
                                    "its generator made (a defect: please report it)",
                                    kind));
        // The report names the files it read by the stage's working folder; name them by the
        // site folder instead (inputs/...), so the same config writes the same report.
        const std::string prefix = inputs.string() + "/";
        std::function<void(nlohmann::json&)> relative = [&](nlohmann::json& j) {
            if (j.is_string() && j.get<std::string>().rfind(prefix, 0) == 0)
                j = "inputs/" + j.get<std::string>().substr(prefix.size());
            else if (j.is_structured())
                for (auto& v : j) relative(v);
        };
        relative(report);
        site.kind = generated.kind;
        site.surfaceClass = std::move(generated.surfaceClass);
        site.crown = generated.crown;
        site.fieldToeVertex = generated.fieldToeVertex;
        site.parameters = std::move(generated.parameters);
        site.constraints = std::move(generated.constraints);
    }
    writeSite(site, ctx.outputDir(), ctx.provenance().attributes(), ctx.provenance().toJson());
    if (kind == "files") writeSiteInputs(site, inputs, ctx.provenance().attributes());
    report["kind"] = kind;
    report["provenance"] = ctx.provenance().toJson();
    writeFileAtomic(ctx.output("site_inputs.json"), report.dump(1));
    auto& s = ctx.summary();
    s["kind"] = site.kind;
    s["cells"] = {site.dem.cols(), site.dem.rows()};
    s["parts"] = site.sourceParts.size();
    for (const char* k : {"min_elevation_m", "max_elevation_m", "source_volume_m3", "part_area_m2", "path_length_m",
                          "path_drop_m", "slip_plane_dip_deg", "slip_plane_dip_azimuth_deg"})
        if (site.constraints.contains(k)) s[k] = site.constraints[k];
}

}  // namespace rockslide
