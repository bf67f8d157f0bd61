#pragma once
// Where the features of a GIS file lie, in another CRS: the bounding box a crop must keep (the
// release polygons, a path polyline, a thickness raster). GDAL types stay in the .cpp.
#include <array>
#include <filesystem>
#include <string>

namespace rockslide {

struct VectorExtent {
    std::array<double, 4> box{};  // xmin, ymin, xmax, ymax in the target CRS
    bool raster = false;          // the file was read as a raster (its valid cells' footprint)
    long features = 0;            // vector: geometries read; raster: valid cells
};

// The bounding box, in the CRS given by `targetWkt`, of
// - a vector file (any OGR format: GeoJSON, GeoPackage, Shapefile, ...): every geometry of every
//   layer, transformed vertex by vertex (a long straight edge in the file's CRS is taken as its
//   end points);
// - a raster (any GDAL format): the footprint of band 1's valid (not nodata) cells, its edges
//   densified (21 points) before the transformation.
// Throws IoError naming the file, with a fix that names `key`, when the file is missing or not
// GIS data, has no CRS, cannot be transformed, or holds no feature / valid cell.
VectorExtent readVectorExtent(const std::filesystem::path& file, const std::string& targetWkt, const std::string& key);

}  // namespace rockslide
