#include "terrain/Polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockslide {

double azimuthDeg(const Point2& from, const Point2& to) {
    double a = std::atan2(to[0] - from[0], to[1] - from[1]) * 180.0 / M_PI;
    return a < 0 ? a + 360.0 : a;
}

Point2 directionOfAzimuth(double azimuthDeg) {
    double a = azimuthDeg * M_PI / 180.0;
    return {std::sin(a), std::cos(a)};
}

double polygonArea(const std::vector<Point2>& ring) {
    double a = 0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const auto& p = ring[i];
        const auto& q = ring[(i + 1) % ring.size()];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return 0.5 * a;
}

bool pointInPolygon(const Point2& p, const std::vector<Point2>& ring) {
    bool inside = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const auto& a = ring[i];
        const auto& b = ring[j];
        if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
    }
    return inside;
}

Polyline::Polyline(std::vector<Point2> points) : m_points(std::move(points)) {
    m_cumulative.assign(m_points.size(), 0.0);
    for (std::size_t i = 1; i < m_points.size(); ++i)
        m_cumulative[i] = m_cumulative[i - 1] + std::hypot(m_points[i][0] - m_points[i - 1][0], m_points[i][1] - m_points[i - 1][1]);
}

Point2 Polyline::pointAt(double s) const {
    if (m_points.empty()) return {0, 0};
    if (m_points.size() == 1 || s <= 0) return m_points.front();
    if (s >= length()) return m_points.back();
    std::size_t i = static_cast<std::size_t>(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), s) - m_cumulative.begin()) - 1;
    i = std::min(i, m_points.size() - 2);
    double len = m_cumulative[i + 1] - m_cumulative[i];
    double t = len > 0 ? (s - m_cumulative[i]) / len : 0.0;
    return {m_points[i][0] + t * (m_points[i + 1][0] - m_points[i][0]), m_points[i][1] + t * (m_points[i + 1][1] - m_points[i][1])};
}

Point2 Polyline::directionAt(double s) const {
    if (m_points.size() < 2) return {1, 0};
    std::size_t i = static_cast<std::size_t>(std::upper_bound(m_cumulative.begin(), m_cumulative.end(), s) - m_cumulative.begin());
    i = std::clamp<std::size_t>(i, 1, m_points.size() - 1) - 1;
    double dx = m_points[i + 1][0] - m_points[i][0], dy = m_points[i + 1][1] - m_points[i][1];
    double l = std::hypot(dx, dy);
    return {dx / l, dy / l};
}

Polyline::Projection Polyline::project(const Point2& p, bool openEnd) const {
    Projection best;
    best.distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < m_points.size(); ++i) {
        const Point2& a = m_points[i];
        const Point2& b = m_points[i + 1];
        double dx = b[0] - a[0], dy = b[1] - a[1];
        double l2 = dx * dx + dy * dy;
        const bool last = i + 2 == m_points.size();
        double t = l2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2 : 0.0;
        t = std::max(t, 0.0);
        if (!(openEnd && last)) t = std::min(t, 1.0);
        double qx = a[0] + t * dx, qy = a[1] + t * dy;
        double d = std::hypot(p[0] - qx, p[1] - qy);
        if (d < best.distance) {
            best.distance = d;
            best.s = m_cumulative[i] + t * std::sqrt(l2);
            best.segment = i;
        }
    }
    return best;
}

}  // namespace rockslide
