#pragma once
// GDAL-backed reading and writing of rasters and part polygons. GDAL types stay in the .cpp.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "terrain/Raster.hpp"

namespace rockslide {

enum class RasterType { Float32, Byte, Int32 };

struct GeoTiffOptions {
    RasterType type = RasterType::Float32;
    bool hasNodata = true;
    double nodata = -9999.0;   // NaN cells are written as this value
    std::map<std::string, std::string> metadata;  // provenance etc., GeoTIFF metadata items
    std::string bandDescription;                  // e.g. "elevation (m)"
    std::string unit;                             // band unit type, e.g. "m"
};

// Writes a single-band, north-up GeoTIFF (DEFLATE) with the raster's CRS, atomically
// (temporary name in the same folder, then rename). Throws IoError.
void writeGeoTiff(const Raster& raster, const std::filesystem::path& path, const GeoTiffOptions& options = {});

// Reads band 1 of a north-up raster in a projected CRS as is (nodata -> NaN). For the
// project's own files; user DEMs go through DemIngest. Throws IoError.
Raster readRaster(const std::filesystem::path& path);
// Metadata items of the default domain (provenance lives there).
std::map<std::string, std::string> readRasterMetadata(const std::filesystem::path& path);

// WKT of an EPSG code (throws ConfigError on an unknown code).
std::string wktFromEpsg(int epsg);

// Transforms (x, y) points from one EPSG CRS to another, in the traditional GIS axis order
// (x = easting / longitude, y = northing / latitude).
std::vector<std::array<double, 2>> transformPoints(const std::vector<std::array<double, 2>>& points, int fromEpsg,
                                                   int toEpsg);

// One polygon (outer ring, closed or not) with string/number properties.
struct PolygonFeature {
    std::vector<std::array<double, 2>> ring;
    std::map<std::string, double> numbers;
    std::map<std::string, long long> integers;
    std::map<std::string, std::string> strings;
};

// GeoPackage layer in the given CRS, written atomically. Throws IoError.
void writePolygonsGpkg(const std::vector<PolygonFeature>& features, int epsg, const std::filesystem::path& path,
                       const std::string& layerName, const std::map<std::string, std::string>& metadata);

}  // namespace rockslide
