#include "stages/TerrainIngestStage.hpp"

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "terrain/DemIngest.hpp"
#include "terrain/RasterIo.hpp"

namespace rockslide {

std::string TerrainIngestStage::name() const { return "terrain.ingest"; }
std::string TerrainIngestStage::summary() const {
    return "reads a DEM (any GDAL raster, or terrain.site's), reprojects to metres, crops (to domain, or off the "
           "nodata at its edges), fills small holes";
}

void TerrainIngestStage::declareOptions(OptionSet& o) const {
    o.add("dem", OptionType::Path, "\"site\" = terrain.site's reconstruction, else a DEM file (GeoTIFF, COG, ASCII grid, ...)")
        .choices({"site"})
        .mustExist()
        .defaultValue("site");
    o.add("target_epsg", OptionType::Integer, "output CRS; 0 keeps a projected metric CRS (geographic -> its UTM zone)")
        .min(0)
        .max(999999)
        .defaultValue(0);
    o.add("source_epsg", OptionType::Integer, "CRS to assume for a DEM that has none (0: refuse such files)")
        .min(0)
        .max(999999)
        .defaultValue(0);
    o.add("resolution_m", OptionType::Number, "cell size when reprojecting (0: GDAL's suggestion)")
        .unit("m")
        .min(0.0)
        .defaultValue(0.0);
    o.add("domain", OptionType::NumberList,
          "crop to [xmin, ymin, xmax, ymax] in the output CRS; null = whole DEM, or, when nodata reaches its border, "
          "the largest rectangle free of that nodata (that holds the contain files)")
        .unit("m")
        .listSize(4, 4)
        .nullable()
        .defaultValue(nullptr);
    o.add("max_resolution_m", OptionType::Number, "refuse DEMs with coarser cells")
        .unit("m")
        .min(0.0, true)
        .defaultValue(100.0);
    o.add("max_hole_cells", OptionType::Integer,
          "interior nodata regions up to this size are filled (IDW), larger ones refused (nodata connected to the "
          "border is cropped away instead)")
        .min(0)
        .defaultValue(25);
    o.add("contain", OptionType::PathList,
          "GIS files the DEM must still hold after the crop: vector features (GeoJSON, GeoPackage, Shapefile, ...; "
          "their bounding box) or rasters (their valid cells), in any CRS")
        .mustExist()
        .defaultValue(nlohmann::json::array());
}

std::vector<std::string> TerrainIngestStage::inputs(const Options& o) const {
    if (o.string("dem") == "site") return {"terrain.site"};
    return {};
}

void TerrainIngestStage::validate(const Options& o, Validator& v) const {
    if (!o.isNull("domain")) {
        auto d = o.numbers("domain");
        if (!(d[0] < d[2] && d[1] < d[3]))
            v.fail("domain", "must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax", "swap the corners");
    }
}

std::vector<std::filesystem::path> TerrainIngestStage::externalFiles(const Options& o) const {
    std::vector<std::filesystem::path> files;
    if (o.string("dem") != "site") files.emplace_back(o.string("dem"));
    for (const auto& c : o.strings("contain")) {
        files.emplace_back(c);
        // A Shapefile's geometry, attributes and CRS live in its companions.
        if (files.back().extension() == ".shp")
            for (const char* ext : {".shx", ".dbf", ".prj"}) {
                std::filesystem::path side = std::filesystem::path(c).replace_extension(ext);
                if (std::filesystem::exists(side)) files.push_back(side);
            }
    }
    return files;
}

void TerrainIngestStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    const bool fromSite = o.string("dem") == "site";
    const std::filesystem::path file = fromSite ? ctx.inputDir("terrain.site") / "dem.tif" : std::filesystem::path(o.string("dem"));
    DemIngestOptions opt;
    opt.targetEpsg = static_cast<int>(o.integer("target_epsg"));
    opt.sourceEpsg = static_cast<int>(o.integer("source_epsg"));
    opt.resolutionM = o.number("resolution_m");
    if (!o.isNull("domain")) {
        auto d = o.numbers("domain");
        opt.domain = std::array<double, 4>{d[0], d[1], d[2], d[3]};
    }
    opt.maxResolutionM = o.number("max_resolution_m");
    opt.maxHoleCells = static_cast<int>(o.integer("max_hole_cells"));
    for (const auto& c : o.strings("contain")) opt.contain.emplace_back(c);
    DemIngestReport rep;
    Raster dem = ingestDem(file, opt, &rep);
    GeoTiffOptions g;
    g.metadata = ctx.provenance().attributes();
    g.metadata["rockslide_source_dem"] = file.string();
    g.bandDescription = "elevation";
    g.unit = "m";
    writeGeoTiff(dem, ctx.output("dem.tif"), g);
    nlohmann::json j = rep.toJson();
    j["source"] = fromSite ? "terrain.site" : "file";
    j["provenance"] = ctx.provenance().toJson();
    writeFileAtomic(ctx.output("ingest.json"), j.dump(1));
    auto& s = ctx.summary();
    s["resolution_m"] = rep.cellSize;
    s["cells"] = {rep.cols, rep.rows};
    s["epsg"] = rep.epsg;
    s["extent"] = j["extent"];
    s["nodata_filled_cells"] = rep.filledCells;
    s["reprojected"] = rep.reprojected;
    s["crop"] = j["crop"]["reason"];
    if (rep.cropReason == "edge_nodata") {
        s["edge_nodata_cells_cropped"] = rep.edgeNodataCells;
        log::info("terrain.ingest: cropped {} from [{:.1f}, {:.1f}, {:.1f}, {:.1f}] to [{:.1f}, {:.1f}, {:.1f}, {:.1f}] "
                  "(EPSG:{}): the largest rectangle free of the {} nodata cells connected to its border{} ({} cells "
                  "with an elevation cut off with them)",
                  file.string(), rep.uncroppedExtent[0], rep.uncroppedExtent[1], rep.uncroppedExtent[2],
                  rep.uncroppedExtent[3], rep.extent[0], rep.extent[1], rep.extent[2], rep.extent[3], rep.epsg,
                  rep.edgeNodataCells, rep.containFiles.empty() ? "" : " that holds terrain.ingest.contain's features",
                  rep.dataCellsCropped);
    }
}

}  // namespace rockslide
