#include "terrain/SiteData.hpp"

#include <algorithm>
#include <cmath>

#include "pipeline/AtomicFile.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {
namespace {

nlohmann::json pointJson(const Point2& p) { return nlohmann::json::array({p[0], p[1]}); }

}  // namespace

std::string sourcePartsGeoJson(const std::vector<SourcePart>& parts, int epsg, const nlohmann::json& provenanceJson) {
    nlohmann::json fc;
    fc["type"] = "FeatureCollection";
    fc["name"] = "source_parts";
    fc["crs"] = {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + std::to_string(epsg)}}}};
    fc["features"] = nlohmann::json::array();
    for (const auto& part : parts) {
        nlohmann::json ring = nlohmann::json::array();
        for (const auto& p : part.polygon) ring.push_back(pointJson(p));
        if (!part.polygon.empty()) ring.push_back(pointJson(part.polygon.front()));
        fc["features"].push_back({{"type", "Feature"},
                                  {"properties",
                                   {{"part", part.id},
                                    {"name", part.name},
                                    {"area_m2", part.polygonAreaM2},
                                    {"raster_area_m2", part.rasterAreaM2},
                                    {"volume_m3", part.volumeM3},
                                    {"release_time_s", part.releaseTimeS}}},
                                  {"geometry", {{"type", "Polygon"}, {"coordinates", nlohmann::json::array({ring})}}}});
    }
    if (!provenanceJson.is_null()) fc["provenance"] = provenanceJson;
    return fc.dump(1);
}

nlohmann::json measureSiteBasics(const SiteData& site) {
    nlohmann::json j;
    const Raster& dem = site.dem;
    double zmin = 1e300, zmax = -1e300;
    int cmax = 0, rmax = 0;
    for (int r = 0; r < dem.rows(); ++r)
        for (int c = 0; c < dem.cols(); ++c) {
            double z = dem.at(c, r);
            if (z < zmin) zmin = z;
            if (z > zmax) {
                zmax = z;
                cmax = c;
                rmax = r;
            }
        }
    j["min_elevation_m"] = zmin;
    j["max_elevation_m"] = zmax;
    j["max_elevation_at"] = {dem.cellCenterX(cmax), dem.cellCenterY(rmax)};
    j["max_elevation_at_fraction_x"] = (dem.cellCenterX(cmax) - dem.minX()) / (dem.maxX() - dem.minX());
    j["domain_m"] = {dem.maxX() - dem.minX(), dem.maxY() - dem.minY()};
    const double cellArea = dem.cellSize() * dem.cellSize();
    double volume = 0, tmin = 1e300, tmax = 0;
    std::map<int, double> area, vol;
    for (std::size_t i = 0; i < site.parts.data().size(); ++i) {
        int p = static_cast<int>(site.parts.data()[i]);
        double t = site.thickness.data()[i];
        if (p > 0) {
            area[p] += cellArea;
            vol[p] += t * cellArea;
            volume += t * cellArea;
            tmin = std::min(tmin, t);
            tmax = std::max(tmax, t);
        }
    }
    j["source_volume_m3"] = volume;
    j["source_area_m2"] = area[1] + area[2] + area[3];
    j["part_area_m2"] = {area[1], area[2], area[3]};
    j["part_volume_m3"] = {vol[1], vol[2], vol[3]};
    j["source_vertical_thickness_m"] = {tmin, tmax};
    Polyline path(site.path);
    j["path_length_m"] = path.length();
    if (!site.path.empty()) {
        double z0 = dem.sample(site.path.front()[0], site.path.front()[1]);
        double z1 = dem.sample(site.path.back()[0], site.path.back()[1]);
        j["path_drop_m"] = z0 - z1;
    }
    return j;
}

void writeSite(const SiteData& site, const std::filesystem::path& folder, const std::map<std::string, std::string>& metadata,
               const nlohmann::json& provenanceJson) {
    std::filesystem::create_directories(folder);
    GeoTiffOptions f32;
    f32.metadata = metadata;
    f32.metadata["rockslide_site_kind"] = site.kind;
    f32.bandDescription = "sliding-surface elevation (source removed)";
    f32.unit = "m";
    writeGeoTiff(site.dem, folder / "dem.tif", f32);
    f32.bandDescription = "source thickness (vertical)";
    writeGeoTiff(site.thickness, folder / "source_thickness.tif", f32);
    GeoTiffOptions byte;
    byte.type = RasterType::Byte;
    byte.hasNodata = false;
    byte.metadata = f32.metadata;
    byte.bandDescription = "source part (0 none, 1 I, 2 II, 3 III)";
    writeGeoTiff(site.parts, folder / "source_parts.tif", byte);
    byte.bandDescription = "surface id (rockslide::SurfaceId)";
    for (int i = 0; i < kSurfaceIdCount; ++i)
        byte.metadata["rockslide_surface_id_" + std::to_string(i)] = surfaceIdName(static_cast<SurfaceId>(i));
    writeGeoTiff(site.surfaceClass, folder / "surface_ids.tif", byte);
    writeFileAtomic(folder / "source_parts.geojson", sourcePartsGeoJson(site.sourceParts, site.epsg, provenanceJson));

    nlohmann::json j;
    j["kind"] = site.kind;
    j["epsg"] = site.epsg;
    j["origin"] = {site.dem.minX(), site.dem.minY()};
    j["resolution_m"] = site.dem.cellSize();
    j["size_cells"] = {site.dem.cols(), site.dem.rows()};
    j["path"] = nlohmann::json::array();
    for (const auto& p : site.path) j["path"].push_back(pointJson(p));
    j["profiles"] = nlohmann::json::array();
    for (const auto& pr : site.profiles) j["profiles"].push_back({{"name", pr.name}, {"from", pointJson(pr.from)}, {"to", pointJson(pr.to)}});
    j["crown"] = {site.crown[0], site.crown[1], site.crown[2]};
    nlohmann::json parts = nlohmann::json::array();
    for (const auto& p : site.sourceParts) {
        nlohmann::json poly = nlohmann::json::array();
        for (const auto& q : p.polygon) poly.push_back(pointJson(q));
        parts.push_back({{"part", p.id},
                         {"name", p.name},
                         {"area_m2", p.rasterAreaM2},
                         {"polygon_area_m2", p.polygonAreaM2},
                         {"volume_m3", p.volumeM3},
                         {"mean_vertical_thickness_m", p.rasterAreaM2 > 0 ? p.volumeM3 / p.rasterAreaM2 : 0.0},
                         {"release_time_s", p.releaseTimeS},
                         {"initial_velocity_m_s", {p.initialVelocity[0], p.initialVelocity[1], p.initialVelocity[2]}},
                         {"polygon", poly}});
    }
    j["release"] = {{"parts", parts}};
    j["surface_ids"] = nlohmann::json::object();
    for (int i = 0; i < kSurfaceIdCount; ++i) j["surface_ids"][surfaceIdName(static_cast<SurfaceId>(i))] = i;
    j["parameters"] = site.parameters;
    j["constraints"] = site.constraints;
    if (!provenanceJson.is_null()) j["provenance"] = provenanceJson;
    writeFileAtomic(folder / "site.json", j.dump(1));
}

const char* sourcePartName(int part) {
    switch (part) {
        case 1: return "I";
        case 2: return "II";
        case 3: return "III";
        default: return "?";
    }
}

}  // namespace rockslide
