#pragma once
// What a synthetic site generator produces (terrain.site's outputs before they are written):
// the sliding-surface DEM, the source, the path and profile lines, and a per-cell surface class.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "terrain/Polyline.hpp"
#include "terrain/Raster.hpp"

namespace rockslide {

// The paper's name of source part 1, 2, 3 ("I", "II", "III"); "?" for anything else.
const char* sourcePartName(int part);

struct SourcePart {
    int id = 0;                    // 1 = I, 2 = II, 3 = III
    std::string name;              // "I"
    std::vector<Point2> polygon;   // CRS coordinates, counter-clockwise, not closed
    double polygonAreaM2 = 0.0;    // of the polygon
    double rasterAreaM2 = 0.0;     // of the cells whose centre lies in it
    double volumeM3 = 0.0;         // sum of source thickness over its cells
    double releaseTimeS = 0.0;
    std::array<double, 3> initialVelocity{};  // m/s at release: east, north, up
    int monitors = 0;                         // monitoring particles of the part
};

struct ProfileLine {
    std::string name;  // "I-I'"
    Point2 from, to;   // CRS coordinates
};

// A monitoring point: where a user wants the flow's arrival time, peak speed, deposit thickness
// and speed history (a hydrograph point in r.avaflow's terms).
struct SitePoint {
    std::string name;
    Point2 at{};  // CRS
};

struct SiteData {
    std::string kind;
    int epsg = 0;
    Raster dem;             // sliding surface (source removed, no deposit), m
    Raster thickness;       // vertical thickness of the source (m), 0 outside
    Raster parts;           // 0 outside, else the part id 1..P
    Raster surfaceClass;    // a SurfaceId value per cell
    // Thalweg polyline crown -> deposit, CRS. It runs on past the field toe (vertex
    // fieldToeVertex, where the field reconstruction ends) as far as debris could go, so that
    // nothing measured along it (front position, run-out) is capped by the polyline's end.
    std::vector<Point2> path;
    int fieldToeVertex = -1;  // index into path; -1: the last vertex
    std::vector<ProfileLine> profiles;
    std::vector<SitePoint> points;  // monitoring points (the flow's arrival and speed there)
    std::array<double, 3> crown{};  // CRS x, y and DEM elevation at the crown
    std::vector<SourcePart> sourceParts;
    nlohmann::json parameters;   // the generator's parameters, as used
    nlohmann::json constraints;  // constraints measured on the produced rasters
};

// Writes dem.tif, source_thickness.tif, source_parts.tif, source_parts.geojson,
// surface_ids.tif and site.json into `folder`, each file atomically and stamped with
// `metadata` (provenance). The GeoJSON is in the site's CRS with a "crs" member, as the
// stage contract asks (QGIS and GDAL read the member).
void writeSite(const SiteData& site, const std::filesystem::path& folder, const std::map<std::string, std::string>& metadata,
               const nlohmann::json& provenanceJson = nlohmann::json());

// The GeoJSON text of the parts (CRS coordinates, "crs" member naming EPSG:epsg).
std::string sourcePartsGeoJson(const std::vector<SourcePart>& parts, int epsg, const nlohmann::json& provenanceJson);

// Measures the constraints every site reports on its own rasters: elevation range and
// location of the maximum, part areas and volumes, thickness range, path length and drop
// (crown -> field toe; "path_polyline_length_m" is the whole polyline's).
nlohmann::json measureSiteBasics(const SiteData& site);

// Checks that terrain.site's folder `siteDir` describes a site on `dem` (terrain.ingest's DEM,
// read from `demFile`): the same EPSG code, and every release part inside the DEM's extent.
// Otherwise an IoError naming demFile and terrain.ingest.dem: the source would be packed on one
// surface and run on another (a user's DEM given to terrain.ingest beside a bundled site). A DEM
// edited on the site's grid (a twin's berm) passes.
void checkSiteOnDem(const std::filesystem::path& siteDir, const Raster& dem, const std::filesystem::path& demFile);

// Each of site.sourceParts' raster area and volume, from site.parts and site.thickness (one
// pass over the cells; the parts' ids are 1..P in order).
void measureSourceParts(SiteData& site);

// site.json's "path" and "field_toe" as read by every stage that uses them.
struct SitePath {
    std::vector<Point2> points;    // the whole polyline, CRS (empty: site.json has no path)
    std::size_t fieldToeVertex = 0;  // points[fieldToeVertex] is the field toe
    double fieldToeChainage() const;         // arc length crown -> field toe, m
    std::vector<Point2> toFieldToe() const;  // points[0 .. fieldToeVertex]
};
// Throws IoError naming `file` and the key when "path" or "field_toe" is malformed; a missing
// "field_toe" means the last vertex (sites written before the path was extended).
SitePath sitePathFromJson(const nlohmann::json& site, const std::string& file);

// site.json's "points" (none when the key is absent). Throws IoError naming `file` when malformed.
std::vector<SitePoint> sitePointsFromJson(const nlohmann::json& site, const std::string& file);

}  // namespace rockslide
