#include "terrain/Raster.hpp"

#include <algorithm>
#include <limits>

namespace rockslide {

Raster::Raster(int cols, int rows, double originX, double originY, double cellSize, double fill)
    : m_cols(cols),
      m_rows(rows),
      m_originX(originX),
      m_originY(originY),
      m_cellSize(cellSize),
      m_data(static_cast<std::size_t>(std::max(cols, 0)) * static_cast<std::size_t>(std::max(rows, 0)), fill) {}

double Raster::sample(double x, double y) const {
    if (m_cols <= 0 || m_rows <= 0) return std::numeric_limits<double>::quiet_NaN();
    // Continuous cell coordinates with cell centres at integers.
    double fc = (x - m_originX) / m_cellSize - 0.5;
    double fr = (m_originY - y) / m_cellSize - 0.5;
    fc = std::clamp(fc, 0.0, static_cast<double>(m_cols - 1));
    fr = std::clamp(fr, 0.0, static_cast<double>(m_rows - 1));
    int c0 = std::min(static_cast<int>(fc), std::max(m_cols - 2, 0));
    int r0 = std::min(static_cast<int>(fr), std::max(m_rows - 2, 0));
    int c1 = std::min(c0 + 1, m_cols - 1);
    int r1 = std::min(r0 + 1, m_rows - 1);
    double tx = fc - c0, ty = fr - r0;
    double z00 = at(c0, r0), z10 = at(c1, r0), z01 = at(c0, r1), z11 = at(c1, r1);
    // Skip neighbours with zero weight so a NaN outside the footprint does not spread.
    auto w = [](double a, double wa, double b, double wb) {
        if (wa == 0.0) return b;
        if (wb == 0.0) return a;
        return a * wa + b * wb;
    };
    double top = w(z00, 1.0 - tx, z10, tx);
    double bottom = w(z01, 1.0 - tx, z11, tx);
    return w(top, 1.0 - ty, bottom, ty);
}

Raster Raster::likeThis(double fill) const {
    Raster r(m_cols, m_rows, m_originX, m_originY, m_cellSize, fill);
    r.m_crsWkt = m_crsWkt;
    r.m_epsg = m_epsg;
    return r;
}

}  // namespace rockslide
