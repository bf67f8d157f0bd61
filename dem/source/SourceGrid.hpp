#pragma once
// The source volume on a regular grid, in the local frame (x east, y north, z up, m): the slip
// surface elevation, the thickness of the mass above it, and the part id of each cell. Row 0 is
// the northern row (as terrain/Raster.hpp); cell (col, row) covers
//   x in [originX + col*cellSize, originX + (col+1)*cellSize),
//   y in (originY - (row+1)*cellSize, originY - row*cellSize].
// Kept free of GDAL: the source stage fills it from the terrain rasters.
#include <cstdint>
#include <vector>

#include "dem/Types.hpp"

namespace rockslide::dem {

struct SourceGrid {
    int cols = 0, rows = 0;
    double originX = 0.0, originY = 0.0;  // west and north edges, m
    double cellSize = 1.0;                // m
    std::vector<double> bottom;           // slip-surface elevation at cell centres, m
    std::vector<double> thickness;        // m, 0 outside the source
    std::vector<std::int32_t> part;       // 0 outside, else the part id 1..N (N >= 1, no gaps)

    std::size_t index(int col, int row) const { return static_cast<std::size_t>(row) * cols + col; }
    // The cell holding (x, y), or false outside the grid.
    bool cellOf(double x, double y, int& col, int& row) const;
    // Part id at (x, y): 0 outside the grid or the source.
    std::int32_t partAt(double x, double y) const;
    // Bilinear interpolation between cell centres, clamped at the border (dem/Bilinear.hpp).
    double bottomAt(double x, double y) const;
    double topAt(double x, double y) const;  // bottom + thickness, bilinear
    // Unit upward normal of the slip surface at (x, y), from central differences.
    Vec3 bottomNormal(double x, double y) const;
    // Volume between the two surfaces over cells with part > 0, m^3.
    double bulkVolume() const;
    // N: the largest part id of a cell inside the source (0 when there is none).
    int partCount() const;
    // Throws ParameterError if sizes disagree, values are not finite inside the source, or the
    // part ids inside it are not 1..N without gaps.
    void check() const;

private:
    double bilinear(const std::vector<double>& field, double x, double y) const;
};

}  // namespace rockslide::dem
