#pragma once
// A flow path derived from the DEM, for a site whose user gives none: depressions filled with
// Priority-Flood+epsilon (Barnes, Lehman & Mulla 2014, Computers & Geosciences 62, 117-127,
// Algorithm 3), so that every cell drains to the DEM's edge; then the D8 steepest descent from
// a start point down to the edge; then smoothed, so that the chainage measured along it does
// not carry D8's zigzag.
#include <vector>

#include "terrain/Polyline.hpp"
#include "terrain/Raster.hpp"

namespace rockslide {

// The DEM with every depression raised to its spill level, and the flats of the filled cells
// given a gradient of one unit in the last place (std::nextafter) per cell away from the
// outlet: each cell not on the edge then has a strictly lower neighbour. Cells on the DEM's
// border (and next to NaN cells) are the outlets. NaN cells stay NaN.
Raster fillDepressions(const Raster& dem);

// The D8 steepest-descent path over `filled` (the output of fillDepressions) from the cell
// holding `start` to the first cell on the border: the cell centres, in CRS coordinates. Each
// step goes to the neighbour with the largest drop per unit distance. Throws std::invalid_argument
// when `start` lies outside the raster.
std::vector<Point2> steepestDescentPath(const Raster& filled, const Point2& start);

// A moving average of the vertices over `halfWindow` vertices on each side (the ends kept),
// then Douglas-Peucker simplification with `tolerance` (m).
std::vector<Point2> smoothPath(const std::vector<Point2>& points, int halfWindow, double tolerance);

}  // namespace rockslide
