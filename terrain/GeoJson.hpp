#pragma once
// The one GeoJSON writer: a FeatureCollection of Polygon features in the RFC 7946 layout,
// with the legacy "crs" member naming the EPSG code when the coordinates are projected, so
// QGIS and GDAL place the file correctly (RFC 7946 itself allows WGS 84 only; GDAL's GeoJSON
// driver reads that member).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "terrain/Polyline.hpp"

namespace rockslide {

struct GeoJsonPolygon {
    // The exterior ring first, then any holes, in CRS coordinates; open or closed (the writer
    // repeats a ring's first position at its end where it is not there already).
    std::vector<std::vector<Point2>> rings;
    nlohmann::json properties = nlohmann::json::object();  // null is written as {}
};

struct GeoJsonLine {
    std::vector<Point2> points;  // CRS coordinates
    nlohmann::json properties = nlohmann::json::object();
};

// epsg > 0 adds the "crs" member; a non-empty name adds "name" (the layer name GDAL reads).
nlohmann::json polygonFeatureCollection(const std::vector<GeoJsonPolygon>& features, int epsg,
                                        const std::string& name = "");
struct GeoJsonPoint {
    Point2 point{};  // CRS coordinates
    nlohmann::json properties = nlohmann::json::object();
};

// The same for Point features (monitoring points).
nlohmann::json pointFeatureCollection(const std::vector<GeoJsonPoint>& features, int epsg, const std::string& name = "");
// The same for LineString features (a path, profile lines).
nlohmann::json lineFeatureCollection(const std::vector<GeoJsonLine>& features, int epsg, const std::string& name = "");

}  // namespace rockslide
