#include "dem/MeshSurface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockslide::dem {

MeshSurface::MeshSurface(const WallMesh& mesh) : m_mesh(mesh) {
    if (mesh.triangles.empty()) return;
    double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
    m_x0 = m_y0 = std::numeric_limits<double>::infinity();
    for (const Vec3& v : mesh.vertices) {
        m_x0 = std::min(m_x0, v.x());
        m_y0 = std::min(m_y0, v.y());
        x1 = std::max(x1, v.x());
        y1 = std::max(y1, v.y());
    }
    // About one triangle per cell on average.
    const double area = std::max((x1 - m_x0) * (y1 - m_y0), 1e-12);
    m_cell = std::max(std::sqrt(area / static_cast<double>(mesh.triangles.size())), 1e-9);
    m_nx = static_cast<std::int64_t>((x1 - m_x0) / m_cell) + 1;
    m_ny = static_cast<std::int64_t>((y1 - m_y0) / m_cell) + 1;
    std::vector<std::vector<std::int32_t>> cells(static_cast<std::size_t>(m_nx * m_ny));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        double ax = 1e300, ay = 1e300, bx = -1e300, by = -1e300;
        for (auto v : mesh.triangles[t]) {
            ax = std::min(ax, mesh.vertices[v].x());
            ay = std::min(ay, mesh.vertices[v].y());
            bx = std::max(bx, mesh.vertices[v].x());
            by = std::max(by, mesh.vertices[v].y());
        }
        const auto i0 = static_cast<std::int64_t>((ax - m_x0) / m_cell), i1 = static_cast<std::int64_t>((bx - m_x0) / m_cell);
        const auto j0 = static_cast<std::int64_t>((ay - m_y0) / m_cell), j1 = static_cast<std::int64_t>((by - m_y0) / m_cell);
        for (std::int64_t j = j0; j <= std::min(j1, m_ny - 1); ++j)
            for (std::int64_t i = i0; i <= std::min(i1, m_nx - 1); ++i)
                cells[static_cast<std::size_t>(j * m_nx + i)].push_back(static_cast<std::int32_t>(t));
    }
    m_start.assign(cells.size() + 1, 0);
    for (std::size_t c = 0; c < cells.size(); ++c) {
        m_start[c + 1] = m_start[c] + static_cast<std::int32_t>(cells[c].size());
        m_items.insert(m_items.end(), cells[c].begin(), cells[c].end());
    }
}

double MeshSurface::heightAt(double x, double y) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (m_start.empty()) return nan;
    const auto i = static_cast<std::int64_t>(std::floor((x - m_x0) / m_cell));
    const auto j = static_cast<std::int64_t>(std::floor((y - m_y0) / m_cell));
    if (i < 0 || j < 0 || i >= m_nx || j >= m_ny) return nan;
    double best = nan;
    const std::size_t c = static_cast<std::size_t>(j * m_nx + i);
    for (std::int32_t k = m_start[c]; k < m_start[c + 1]; ++k) {
        const auto& tri = m_mesh.triangles[m_items[k]];
        const Vec3 &a = m_mesh.vertices[tri[0]], &b = m_mesh.vertices[tri[1]], &p = m_mesh.vertices[tri[2]];
        // Barycentric coordinates in the horizontal plane; a vertical facet (zero area) is skipped.
        const double det = (b.x() - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (b.y() - a.y());
        if (std::abs(det) < 1e-12) continue;
        const double u = ((x - a.x()) * (p.y() - a.y()) - (p.x() - a.x()) * (y - a.y())) / det;
        const double v = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        constexpr double eps = 1e-9;
        if (u < -eps || v < -eps || u + v > 1.0 + eps) continue;
        const double z = a.z() + u * (b.z() - a.z()) + v * (p.z() - a.z());
        if (std::isnan(best) || z > best) best = z;
    }
    return best;
}

double MeshSurface::clearance(const Vec3& centre, double radius) const {
    return centre.z() - heightAt(centre.x(), centre.y()) - radius;
}

std::size_t MeshSurface::liftCentresAbove(std::span<Vec3> centres, std::span<const double> radii, double gap) const {
    std::size_t moved = 0;
    for (std::size_t i = 0; i < centres.size(); ++i) {
        const double h = heightAt(centres[i].x(), centres[i].y());
        if (std::isnan(h) || centres[i].z() >= h) continue;
        centres[i].z() = h + radii[i] + gap;
        ++moved;
    }
    return moved;
}

}  // namespace rockslide::dem
