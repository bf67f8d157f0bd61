#pragma once
// Reads any GDAL raster DEM (GeoTIFF, COG, Arc/Info ASCII grid, ...) into a north-up Raster
// in a projected metric CRS: reprojects geographic (or non-metric, rotated, non-square) input,
// crops to a domain, or, when nodata reaches the raster's border (the wedges a reprojection
// leaves, a DEM's ragged margin), to the largest rectangle free of it that holds the landslide;
// fills small interior nodata holes and refuses large ones. Every bad input is an IoError /
// ConfigError that names the file and says how to fix it.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "terrain/Raster.hpp"

namespace rockslide {

struct DemIngestOptions {
    int targetEpsg = 0;        // 0: keep a projected metric CRS; geographic -> UTM zone of the centre
    int sourceEpsg = 0;        // CRS to assume when the file has none (0: refuse such files)
    double resolutionM = 0.0;  // output cell size when reprojecting (0: GDAL's suggestion)
    std::optional<std::array<double, 4>> domain;  // xmin, ymin, xmax, ymax in the target CRS
    double maxResolutionM = 100.0;                // refuse coarser DEMs
    int maxHoleCells = 25;     // interior nodata regions up to this many cells are filled, larger refused
    // GIS files (vector features, or rasters: their valid cells) the cropped DEM must contain.
    std::vector<std::filesystem::path> contain;
    std::string containKey;  // the config key that gave `contain`, for errors ("" = keyPrefix + ".contain")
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
    // What the crop did: "none", "domain" (terrain.ingest.domain) or "edge_nodata" (automatic).
    std::string cropReason = "none";
    std::array<double, 4> uncroppedExtent{};  // before the crop (after any reprojection)
    long edgeNodataCells = 0;                 // nodata cells connected to the border, all cropped away
    long dataCellsCropped = 0;                // cells with an elevation that the crop cut off with them
    std::optional<std::array<double, 4>> containExtent;  // the contain files' features' bounding box
    std::vector<std::string> containFiles;
    double minElevation = 0.0, maxElevation = 0.0;
    nlohmann::json toJson() const;
};

// A window of whole cells: columns [col0, col1), rows [row0, row1) (row 0 at the north edge).
struct CellWindow {
    int col0 = 0, row0 = 0, col1 = 0, row1 = 0;
    int cols() const { return col1 - col0; }
    int rows() const { return row1 - row0; }
    long long cells() const { return static_cast<long long>(cols()) * rows(); }
    bool contains(const CellWindow& w) const {
        return col0 <= w.col0 && row0 <= w.row0 && col1 >= w.col1 && row1 >= w.row1;
    }
    bool operator==(const CellWindow&) const = default;
};

// Edge nodata: the NaN cells 4-connected, through NaN cells, to the raster's border (1 = edge
// nodata, row-major). Every other NaN region is an interior hole.
std::vector<char> edgeNodataMask(const Raster& raster);

// The largest-area window whose cells are all free (free[row * cols + col] != 0) and that contains
// `required` when one is given; nullopt when there is none. Ties go to the first found (rows from
// the north, then columns from the west), so the answer is deterministic. The maximal-rectangle
// algorithm: each row's column heights of free cells form a histogram whose largest rectangles a
// stack finds in O(cols) (every maximal free rectangle is one of the candidates, so filtering them
// by `required` gives the constrained optimum), O(cols * rows) in all.
std::optional<CellWindow> largestFreeWindow(const std::vector<char>& free, int cols, int rows,
                                            const std::optional<CellWindow>& required = std::nullopt);

Raster ingestDem(const std::filesystem::path& file, const DemIngestOptions& options, DemIngestReport* report = nullptr);

// UTM zone EPSG code (WGS 84) for a longitude/latitude in degrees.
int utmEpsgFor(double lonDeg, double latDeg);

}  // namespace rockslide
