#include "stages/TerrainProductsStage.hpp"

#include "pipeline/AtomicFile.hpp"
#include "pipeline/StageContext.hpp"
#include "terrain/GeoJson.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteData.hpp"
#include "terrain/TerrainAnalysis.hpp"

namespace rockslide {

std::string TerrainProductsStage::name() const { return "terrain.products"; }
std::string TerrainProductsStage::summary() const {
    return "GIS products: DEM, hillshade, slope, source thickness, part polygons (GeoJSON + GeoPackage), path and profile lines";
}

void TerrainProductsStage::declareOptions(OptionSet& o) const {
    o.add("sun_azimuth_deg", OptionType::Number, "hillshade light direction, clockwise from north").unit("deg").min(0.0).max(360.0).defaultValue(315.0);
    o.add("sun_altitude_deg", OptionType::Number, "hillshade light altitude").unit("deg").min(0.0).max(90.0).defaultValue(45.0);
    o.add("z_factor", OptionType::Number, "vertical exaggeration of the hillshade").min(0.0, true).defaultValue(1.0);
}

std::vector<std::string> TerrainProductsStage::inputs(const Options&) const { return {"terrain.ingest", "terrain.site"}; }
void TerrainProductsStage::validate(const Options&, Validator&) const {}
std::vector<std::filesystem::path> TerrainProductsStage::externalFiles(const Options&) const { return {}; }

void TerrainProductsStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    const auto ingest = ctx.inputDir("terrain.ingest");
    const auto site = ctx.inputDir("terrain.site");
    Raster dem = readRaster(ingest / "dem.tif");
    checkSiteOnDem(site, dem, ingest / "dem.tif");
    GeoTiffOptions f32;
    f32.metadata = ctx.provenance().attributes();
    f32.unit = "m";
    f32.bandDescription = "elevation";
    writeGeoTiff(dem, ctx.output("dem.tif"), f32);
    f32.unit = "deg";
    f32.bandDescription = "slope (Horn 1981)";
    writeGeoTiff(slopeDegrees(dem), ctx.output("slope.tif"), f32);
    GeoTiffOptions byte;
    byte.type = RasterType::Byte;
    byte.nodata = 0;
    byte.metadata = f32.metadata;
    byte.bandDescription = "hillshade";
    writeGeoTiff(hillshade(dem, o.number("sun_azimuth_deg"), o.number("sun_altitude_deg"), o.number("z_factor")),
                 ctx.output("hillshade.tif"), byte);
    Raster thickness = readRaster(site / "source_thickness.tif");
    f32.unit = "m";
    f32.bandDescription = "source thickness (vertical)";
    writeGeoTiff(thickness, ctx.output("source_thickness.tif"), f32);

    // Part polygons: the site's GeoJSON (site CRS with a "crs" member, as the contract has it),
    // a GeoPackage in the same CRS, and an RFC 7946 GeoJSON in WGS 84 longitude/latitude.
    nlohmann::json parts = nlohmann::json::parse(readFile(site / "source_parts.geojson"));
    const int epsg = nlohmann::json::parse(readFile(site / "site.json")).at("epsg").get<int>();
    parts["provenance"] = ctx.provenance().toJson();
    writeFileAtomic(ctx.output("source_parts.geojson"), parts.dump(1));
    std::vector<PolygonFeature> features;
    std::vector<GeoJsonPolygon> wgs;
    for (const auto& f : parts.at("features")) {
        PolygonFeature pf;
        for (const auto& q : f.at("geometry").at("coordinates").at(0)) pf.ring.push_back({q[0].get<double>(), q[1].get<double>()});
        for (const auto& [k, v] : f.at("properties").items()) {
            if (v.is_number_integer()) pf.integers[k] = v.get<long long>();
            else if (v.is_number()) pf.numbers[k] = v.get<double>();
            if (v.is_string()) pf.strings[k] = v.get<std::string>();
        }
        features.push_back(pf);
        wgs.push_back({{transformPoints(pf.ring, epsg, 4326)}, f.at("properties")});
    }
    writePolygonsGpkg(features, epsg, ctx.output("source_parts.gpkg"), "source_parts", ctx.provenance().attributes());
    writeFileAtomic(ctx.output("source_parts_wgs84.geojson"), polygonFeatureCollection(wgs, 0, "source_parts").dump(1));
    nlohmann::json files = {"dem.tif", "hillshade.tif", "slope.tif", "source_thickness.tif", "source_parts.geojson",
                            "source_parts.gpkg", "source_parts_wgs84.geojson"};
    // The path and the profile lines, where the site has them (terrain.site's inputs/).
    for (const char* name : {"path.geojson", "profiles.geojson"}) {
        const auto from = site / "inputs" / name;
        if (!std::filesystem::exists(from)) continue;
        nlohmann::json fc = nlohmann::json::parse(readFile(from));
        fc["provenance"] = ctx.provenance().toJson();
        writeFileAtomic(ctx.output(name), fc.dump(1));
        files.push_back(name);
    }
    ctx.summary()["files"] = files;
}

}  // namespace rockslide
