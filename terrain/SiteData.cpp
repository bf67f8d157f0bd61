#include "terrain/SiteData.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "terrain/GeoJson.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {
namespace {

nlohmann::json pointJson(const Point2& p) { return nlohmann::json::array({p[0], p[1]}); }

std::size_t fieldToeIndex(const SiteData& site) {
    if (site.path.empty()) return 0;
    if (site.fieldToeVertex < 0) return site.path.size() - 1;
    return std::min<std::size_t>(static_cast<std::size_t>(site.fieldToeVertex), site.path.size() - 1);
}

}  // namespace

std::string sourcePartsGeoJson(const std::vector<SourcePart>& parts, int epsg, const nlohmann::json& provenanceJson) {
    std::vector<GeoJsonPolygon> features;
    for (const auto& part : parts)
        features.push_back({{part.polygon},
                            {{"part", part.id},
                             {"name", part.name},
                             {"area_m2", part.polygonAreaM2},
                             {"raster_area_m2", part.rasterAreaM2},
                             {"volume_m3", part.volumeM3},
                             {"release_time_s", part.releaseTimeS}}});
    nlohmann::json fc = polygonFeatureCollection(features, epsg, "source_parts");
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
    // Per part 1..N, N the site's part count (the largest id on the raster).
    const int parts = std::max<int>(static_cast<int>(site.sourceParts.size()), area.empty() ? 0 : area.rbegin()->first);
    double totalArea = 0.0;
    j["part_area_m2"] = nlohmann::json::array();
    j["part_volume_m3"] = nlohmann::json::array();
    for (int p = 1; p <= parts; ++p) {
        totalArea += area[p];
        j["part_area_m2"].push_back(area[p]);
        j["part_volume_m3"].push_back(vol[p]);
    }
    j["source_volume_m3"] = volume;
    j["source_area_m2"] = totalArea;
    j["source_vertical_thickness_m"] = {tmin, tmax};
    Polyline path(site.path);
    j["path_polyline_length_m"] = path.length();
    if (!site.path.empty()) {
        const std::size_t toe = fieldToeIndex(site);
        j["path_length_m"] = path.segmentStart(toe);
        double z0 = dem.sample(site.path.front()[0], site.path.front()[1]);
        double z1 = dem.sample(site.path[toe][0], site.path[toe][1]);
        j["path_drop_m"] = z0 - z1;
    } else {
        j["path_length_m"] = 0.0;
    }
    return j;
}

void checkSiteOnDem(const std::filesystem::path& siteDir, const Raster& dem, const std::filesystem::path& demFile) {
    const auto siteFile = siteDir / "site.json";
    const nlohmann::json site = nlohmann::json::parse(readFile(siteFile));
    const int epsg = site.value("epsg", 0);
    const std::string kind = site.value("kind", std::string("?"));
    const std::string fix = kind == "files"
                                ? "give the DEM once, as terrain.site.dem, and set terrain.ingest.dem: site"
                                : "for your own landslide set terrain.site.kind: files with its dem, release and "
                                  "thickness, and terrain.ingest.dem: site (docs/your-landslide.md)";
    if (epsg != dem.epsg())
        throw IoError(demFile.string(),
                      fmt::format("terrain.ingest.dem is in EPSG:{} but terrain.site ({}) is in EPSG:{}: the source would "
                                  "be packed on one DEM and run on another",
                                  dem.epsg(), kind, epsg),
                      fix);
    // A site.json written by hand may leave out the release's polygons: nothing to check then.
    const nlohmann::json parts = site.contains("release") ? site["release"].value("parts", nlohmann::json::array())
                                                           : nlohmann::json::array();
    for (const auto& part : parts)
        for (const auto& q : part.value("polygon", nlohmann::json::array())) {
            const double x = q.at(0).get<double>(), y = q.at(1).get<double>();
            if (!dem.contains(x, y))
                throw IoError(demFile.string(),
                              fmt::format("terrain.site's ({}) release part {} reaches ({:.1f}, {:.1f}), outside this DEM "
                                          "(x {:.1f}..{:.1f}, y {:.1f}..{:.1f}): terrain.ingest.dem is not the site's DEM",
                                          kind, part.value("name", std::string("?")), x, y, dem.minX(), dem.maxX(),
                                          dem.minY(), dem.maxY()),
                              fix);
        }
}

double SitePath::fieldToeChainage() const {
    return points.empty() ? 0.0 : Polyline(toFieldToe()).length();
}

std::vector<Point2> SitePath::toFieldToe() const {
    if (points.empty()) return {};
    return {points.begin(), points.begin() + static_cast<std::ptrdiff_t>(fieldToeVertex) + 1};
}

SitePath sitePathFromJson(const nlohmann::json& site, const std::string& file) {
    SitePath out;
    if (!site.contains("path")) return out;
    const auto& path = site["path"];
    if (!path.is_array()) throw IoError(file, "path must be a list of [x, y] (CRS coordinates)");
    for (std::size_t k = 0; k < path.size(); ++k) {
        const auto& q = path[k];
        if (!q.is_array() || q.size() < 2 || !q[0].is_number() || !q[1].is_number())
            throw IoError(file, "path[" + std::to_string(k) + "] must be [x, y] (CRS coordinates)",
                          "rerun terrain.site");
        out.points.push_back({q[0].get<double>(), q[1].get<double>()});
    }
    if (out.points.empty()) return out;
    out.fieldToeVertex = out.points.size() - 1;
    if (site.contains("field_toe")) {
        const auto& t = site["field_toe"];
        if (!t.is_object() || !t.contains("vertex") || !t["vertex"].is_number_integer() ||
            t["vertex"].get<long long>() < 0 || t["vertex"].get<long long>() >= static_cast<long long>(out.points.size()))
            throw IoError(file, "field_toe.vertex must be the index of a path vertex (0.." +
                                    std::to_string(out.points.size() - 1) + ")",
                          "rerun terrain.site");
        out.fieldToeVertex = t["vertex"].get<std::size_t>();
    }
    return out;
}

void measureSourceParts(SiteData& site) {
    const double cellArea = site.dem.cellSize() * site.dem.cellSize();
    for (SourcePart& p : site.sourceParts) p.rasterAreaM2 = p.volumeM3 = 0.0;
    for (std::size_t i = 0; i < site.parts.data().size(); ++i) {
        const int id = static_cast<int>(site.parts.data()[i]);
        if (id < 1 || id > static_cast<int>(site.sourceParts.size())) continue;
        SourcePart& p = site.sourceParts[static_cast<std::size_t>(id) - 1];
        p.rasterAreaM2 += cellArea;
        p.volumeM3 += site.thickness.data()[i] * cellArea;
    }
}

std::vector<SitePoint> sitePointsFromJson(const nlohmann::json& site, const std::string& file) {
    std::vector<SitePoint> out;
    if (!site.contains("points")) return out;
    const auto& points = site["points"];
    if (!points.is_array()) throw IoError(file, "points must be a list of {name, point: [x, y]}", "rerun terrain.site");
    for (std::size_t k = 0; k < points.size(); ++k) {
        const auto& p = points[k];
        const bool ok = p.is_object() && p.contains("name") && p["name"].is_string() && p.contains("point") &&
                        p["point"].is_array() && p["point"].size() == 2 && p["point"][0].is_number() &&
                        p["point"][1].is_number();
        if (!ok)
            throw IoError(file, "points[" + std::to_string(k) + "] must be {name, point: [x, y]} (CRS coordinates)",
                          "rerun terrain.site");
        out.push_back({p["name"].get<std::string>(), {p["point"][0].get<double>(), p["point"][1].get<double>()}});
    }
    return out;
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
    if (!site.path.empty()) {
        const std::size_t toe = fieldToeIndex(site);
        j["field_toe"] = {{"vertex", toe},
                          {"point", pointJson(site.path[toe])},
                          {"chainage_m", Polyline(site.path).segmentStart(toe)}};
    }
    j["profiles"] = nlohmann::json::array();
    for (const auto& pr : site.profiles) j["profiles"].push_back({{"name", pr.name}, {"from", pointJson(pr.from)}, {"to", pointJson(pr.to)}});
    j["points"] = nlohmann::json::array();
    for (const auto& pt : site.points) j["points"].push_back({{"name", pt.name}, {"point", pointJson(pt.at)}});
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
                         {"monitors", p.monitors},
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
