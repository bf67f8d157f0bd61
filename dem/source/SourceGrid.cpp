#include "dem/source/SourceGrid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dem/Bilinear.hpp"
#include "dem/Errors.hpp"
#include "dem/source/PartIds.hpp"

namespace rockslide::dem {

bool SourceGrid::cellOf(double x, double y, int& col, int& row) const {
    const double c = std::floor((x - originX) / cellSize);
    const double r = std::floor((originY - y) / cellSize);
    if (!(c >= 0 && r >= 0 && c < cols && r < rows)) return false;
    col = static_cast<int>(c);
    row = static_cast<int>(r);
    return true;
}

std::int32_t SourceGrid::partAt(double x, double y) const {
    int c = 0, r = 0;
    if (!cellOf(x, y, c, r)) return 0;
    return thickness[index(c, r)] > 0.0 ? part[index(c, r)] : 0;
}

double SourceGrid::bilinear(const std::vector<double>& field, double x, double y) const {
    return bilinearAtCentres([&](int c, int r) { return field[index(c, r)]; }, cols, rows,
                             (x - originX) / cellSize - 0.5, (originY - y) / cellSize - 0.5);
}

double SourceGrid::bottomAt(double x, double y) const { return bilinear(bottom, x, y); }

double SourceGrid::topAt(double x, double y) const {
    // Thickness interpolated over source cells only (weights renormalised), so the top surface
    // does not taper to zero within half a cell of the part outline.
    const double fc = std::clamp((x - originX) / cellSize - 0.5, 0.0, cols - 1.0);
    const double fr = std::clamp((originY - y) / cellSize - 0.5, 0.0, rows - 1.0);
    const int c0 = std::min(static_cast<int>(fc), std::max(cols - 2, 0));
    const int r0 = std::min(static_cast<int>(fr), std::max(rows - 2, 0));
    const double tx = fc - c0, ty = fr - r0;
    double sum = 0.0, weight = 0.0;
    for (int dr = 0; dr < 2; ++dr)
        for (int dc = 0; dc < 2; ++dc) {
            const std::size_t k = index(std::min(c0 + dc, cols - 1), std::min(r0 + dr, rows - 1));
            if (!(part[k] > 0 && thickness[k] > 0)) continue;
            const double w = (dc ? tx : 1 - tx) * (dr ? ty : 1 - ty) + 1e-12;
            sum += w * thickness[k];
            weight += w;
        }
    return bilinear(bottom, x, y) + (weight > 0 ? sum / weight : 0.0);
}

Vec3 SourceGrid::bottomNormal(double x, double y) const {
    const double h = cellSize;
    const double dzdx = (bottomAt(x + h, y) - bottomAt(x - h, y)) / (2 * h);
    const double dzdy = (bottomAt(x, y + h) - bottomAt(x, y - h)) / (2 * h);
    return Vec3(-dzdx, -dzdy, 1.0).normalized();
}

double SourceGrid::bulkVolume() const {
    double v = 0.0;
    for (std::size_t i = 0; i < thickness.size(); ++i)
        if (part[i] > 0 && thickness[i] > 0) v += thickness[i];
    return v * cellSize * cellSize;
}

int SourceGrid::partCount() const {
    std::int32_t n = 0;
    for (std::size_t i = 0; i < part.size() && i < thickness.size(); ++i)
        if (part[i] > 0 && thickness[i] > 0) n = std::max(n, part[i]);
    return n;
}

void SourceGrid::check() const {
    const std::size_t n = static_cast<std::size_t>(cols) * rows;
    if (cols < 2 || rows < 2 || !(cellSize > 0) || bottom.size() != n || thickness.size() != n ||
        part.size() != n)
        throw ParameterError("source_grid",
                             "bottom, thickness and part must all be " +
                                  std::to_string(cols) + " x " + std::to_string(rows) +
                                  " (at least 2 x 2) with a positive cell size");
    std::size_t inside = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(bottom[i]))
            throw ParameterError("source_grid",
                                 "slip-surface elevation is not finite at cell " +
                                      std::to_string(i) + " (fill DEM nodata first)");
        if (part[i] > 0 && thickness[i] > 0) ++inside;
    }
    if (inside == 0)
        throw ParameterError("source_grid", "no cell has both a part id and a thickness > 0");
    // Parts 1..N, each with a cell: the run and its outputs index the parts 1..N.
    std::vector<std::int32_t> ids;
    for (std::size_t i = 0; i < n; ++i)
        if (part[i] > 0 && thickness[i] > 0) ids.push_back(part[i]);
    const PartIdScan scan = scanPartIds(ids);
    if (scan.missing)
        throw ParameterError("source_grid",
                             "the source's part ids run to " + std::to_string(scan.parts) + " but part " +
                                 std::to_string(scan.missing) + " has no cell with a thickness > 0",
                             "number the parts 1, 2, 3, ... without gaps");
}

}  // namespace rockslide::dem
