#pragma once
// Reads any GDAL raster DEM (GeoTIFF, COG, Arc/Info ASCII grid, ...) into a north-up Raster
// in a projected metric CRS: reprojects geographic (or non-metric, rotated, non-square) input,
// crops to a domain, fills small nodata holes and refuses large ones. Every bad input is an
// IoError / ConfigError that names the file and says how to fix it.
#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "terrain/Raster.hpp"

namespace rockslide {

struct DemIngestOptions {
    int targetEpsg = 0;        // 0: keep a projected metric CRS; geographic -> UTM zone of the centre
    int sourceEpsg = 0;        // CRS to assume when the file has none (0: refuse such files)
    double resolutionM = 0.0;  // output cell size when reprojecting (0: GDAL's suggestion)
    std::optional<std::array<double, 4>> domain;  // xmin, ymin, xmax, ymax in the target CRS
    double maxResolutionM = 100.0;                // refuse coarser DEMs
    int maxHoleCells = 25;     // nodata regions up to this many cells are filled, larger refused
    std::string keyPrefix = "terrain.ingest";     // for error messages
};

struct DemIngestReport {
    std::string file, driver, sourceCrs, crs;
    int epsg = 0;
    bool reprojected = false, cropped = false;
    int cols = 0, rows = 0;
    double cellSize = 0.0;
    std::array<double, 4> extent{};  // xmin, ymin, xmax, ymax
    long filledCells = 0;
    int filledHoles = 0;
    double minElevation = 0.0, maxElevation = 0.0;
    nlohmann::json toJson() const;
};

Raster ingestDem(const std::filesystem::path& file, const DemIngestOptions& options, DemIngestReport* report = nullptr);

// UTM zone EPSG code (WGS 84) for a longitude/latitude in degrees.
int utmEpsgFor(double lonDeg, double latDeg);

}  // namespace rockslide
