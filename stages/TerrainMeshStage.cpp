#include "stages/TerrainMeshStage.hpp"

#include <chrono>
#include <fstream>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/StageContext.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteData.hpp"
#include "terrain/TinMesher.hpp"

namespace rockslide {

std::string TerrainMeshStage::name() const { return "terrain.mesh"; }
std::string TerrainMeshStage::summary() const {
    return "meshes the DEM into wall triangles (greedy-insertion Delaunay TIN) with a surface id per triangle";
}

void TerrainMeshStage::declareOptions(OptionSet& o) const {
    o.add("target_triangles", OptionType::Integer, "number of wall triangles (13,146 in the paper)")
        .min(2)
        .defaultValue(13146);
    o.add("surface_ids", OptionType::String,
          "where surface ids come from: terrain.site's classes, or the DEM's slope alone (for a DEM without a site)")
        .choices({"site", "slope"})
        .defaultValue("site");
    o.add("steep_slope_deg", OptionType::Number, "with surface_ids: slope, triangles steeper than this are valley sides")
        .unit("deg")
        .min(0.0)
        .max(90.0)
        .defaultValue(30.0);
    o.add("corridor_buffer_m", OptionType::Number, "half-width of the refined corridor around terrain.site's path (0: none)")
        .unit("m")
        .min(0.0)
        .defaultValue(0.0);
    o.add("corridor_max_error_m", OptionType::Number, "vertical error bound inside the corridor")
        .unit("m")
        .min(0.0)
        .defaultValue(0.5);
}

std::vector<std::string> TerrainMeshStage::inputs(const Options& o) const {
    std::vector<std::string> in{"terrain.ingest"};
    if (o.string("surface_ids") == "site" || o.number("corridor_buffer_m") > 0) in.push_back("terrain.site");
    return in;
}

void TerrainMeshStage::validate(const Options& o, Validator& v) const {
    if (o.number("corridor_buffer_m") > 0 && o.number("corridor_max_error_m") <= 0)
        v.fail("corridor_max_error_m", "must be > 0 when corridor_buffer_m is set", "give the error bound in m");
}

std::vector<std::filesystem::path> TerrainMeshStage::externalFiles(const Options&) const { return {}; }

void TerrainMeshStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    Raster dem = readRaster(ctx.inputDir("terrain.ingest") / "dem.tif");
    TinOptions opt;
    opt.targetTriangles = static_cast<int>(o.integer("target_triangles"));
    nlohmann::json site;
    const bool needSite = o.string("surface_ids") == "site" || o.number("corridor_buffer_m") > 0;
    if (needSite) {
        auto f = ctx.inputDir("terrain.site") / "site.json";
        site = nlohmann::json::parse(readFile(f));
        checkSiteOnDem(ctx.inputDir("terrain.site"), dem, ctx.inputDir("terrain.ingest") / "dem.tif");
    }
    if (o.number("corridor_buffer_m") > 0) {
        // The thalweg to the field toe (the extension across the river is for measuring along).
        opt.corridor = sitePathFromJson(site, (ctx.inputDir("terrain.site") / "site.json").string()).toFieldToe();
        opt.corridorBufferM = o.number("corridor_buffer_m");
        opt.corridorMaxErrorM = o.number("corridor_max_error_m");
    }
    auto t0 = std::chrono::steady_clock::now();
    TinResult tin = meshDemGreedy(dem, opt);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.string("surface_ids") == "site")
        assignSurfaceIds(tin, readRaster(ctx.inputDir("terrain.site") / "surface_ids.tif"));
    else
        assignSurfaceIdsBySlope(tin, o.number("steep_slope_deg"));

    MeshFileInfo info;
    info.epsg = dem.epsg();
    info.metadata = ctx.provenance().attributes();
    writeMeshHdf5(tin, ctx.output("mesh.h5"), info);
    writeMeshVtp(tin, ctx.output("mesh.vtp"), info);

    nlohmann::json counts = nlohmann::json::object();
    for (int id = 0; id < kSurfaceIdCount; ++id) counts[surfaceIdName(static_cast<SurfaceId>(id))] = 0;
    for (int id : tin.mesh.surfaceIds) counts[surfaceIdName(static_cast<SurfaceId>(id))] = counts[surfaceIdName(static_cast<SurfaceId>(id))].get<int>() + 1;
    nlohmann::json j = {{"method", "greedy insertion into a Delaunay TIN (Garland & Heckbert 1995), exact integer predicates"},
                        {"triangles", tin.mesh.triangles.size()},
                        {"vertices", tin.mesh.vertices.size()},
                        {"target_triangles", opt.targetTriangles},
                        {"dem_samples", tin.samples},
                        {"max_vertical_error_m", tin.maxErrorM},
                        {"rms_vertical_error_m", tin.rmsErrorM},
                        {"origin_x", tin.originX},
                        {"origin_y", tin.originY},
                        {"epsg", dem.epsg()},
                        {"frame", "local: x = easting - origin_x, y = northing - origin_y, z = elevation (m)"},
                        {"surface_id_counts", counts},
                        {"mesh_seconds", seconds},
                        {"provenance", ctx.provenance().toJson()}};
    if (!opt.corridor.empty()) {
        j["corridor"] = {{"buffer_m", opt.corridorBufferM},
                         {"bound_m", opt.corridorMaxErrorM},
                         {"max_vertical_error_m", tin.corridorMaxErrorM},
                         {"samples", tin.corridorSamples},
                         {"bound_met", tin.corridorBoundMet}};
    }
    writeFileAtomic(ctx.output("mesh.json"), j.dump(1));
    auto& s = ctx.summary();
    s["triangles"] = tin.mesh.triangles.size();
    s["vertices"] = tin.mesh.vertices.size();
    s["max_vertical_error_m"] = tin.maxErrorM;
    s["rms_vertical_error_m"] = tin.rmsErrorM;
}

}  // namespace rockslide
