#pragma once
// The one reader of vector files (any OGR format: GeoJSON, GeoPackage, Shapefile, ...): every
// feature of one layer, its geometry transformed into a target CRS, its attributes as JSON.
// What the user's site (release polygons, path and profile lines) and the friction map read.
// GDAL types stay in the .cpp.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "terrain/Polyline.hpp"

namespace rockslide {

struct VectorFeature {
    long long fid = 0;
    // Polygons (a Polygon or each part of a MultiPolygon): the exterior ring first, then its
    // holes, open (the closing vertex dropped).
    std::vector<std::vector<std::vector<Point2>>> polygons;
    // Lines (a LineString or each part of a MultiLineString).
    std::vector<std::vector<Point2>> lines;
    std::vector<Point2> points;  // a Point or the points of a MultiPoint
    nlohmann::json properties = nlohmann::json::object();  // attribute name -> number, string or null
    double minX = 0, minY = 0, maxX = 0, maxY = 0;          // envelope in the target CRS
};

struct VectorLayer {
    std::string file, layer;
    std::vector<VectorFeature> features;
    std::vector<std::string> fields;  // attribute names, in the layer's order
    bool hasField(const std::string& name) const;
};

// Reads layer `layer` of `file` ("" = the first) with its geometries in the CRS `targetWkt`.
// Throws IoError naming the file (and `fix` as the remedy) when the file cannot be read, holds
// no such layer, has no CRS, or a geometry cannot be transformed. Features without a geometry
// are skipped; geometries of other types (collections, surfaces) are refused.
VectorLayer readVectorLayer(const std::filesystem::path& file, const std::string& targetWkt, const std::string& fix,
                            const std::string& layer = "");

}  // namespace rockslide
