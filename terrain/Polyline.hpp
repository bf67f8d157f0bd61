#pragma once
// A 2-D polyline (a path in plan) with arc-length queries. Azimuths are degrees clockwise from
// north, so the unit direction of azimuth a is (sin a, cos a) in (east, north).
#include <array>
#include <vector>

namespace rockslide {

using Point2 = std::array<double, 2>;

double azimuthDeg(const Point2& from, const Point2& to);  // [0, 360)
Point2 directionOfAzimuth(double azimuthDeg);
// Signed area of a ring (shoelace; > 0 counter-clockwise), m^2.
double polygonArea(const std::vector<Point2>& ring);
bool pointInPolygon(const Point2& p, const std::vector<Point2>& ring);

class Polyline {
public:
    Polyline() = default;
    explicit Polyline(std::vector<Point2> points);
    const std::vector<Point2>& points() const { return m_points; }
    double length() const { return m_cumulative.empty() ? 0.0 : m_cumulative.back(); }
    double segmentStart(std::size_t i) const { return m_cumulative[i]; }  // arc length of vertex i
    std::size_t segmentCount() const { return m_points.size() < 2 ? 0 : m_points.size() - 1; }
    Point2 pointAt(double s) const;        // clamped to [0, length]
    Point2 directionAt(double s) const;    // unit tangent of the segment holding s
    // Nearest point: arc length and distance (>= 0) of p's projection onto the polyline.
    // With openEnd the last segment runs on as a ray past the last vertex, so a point beyond the
    // end gets an arc length > length() (a chainage that is never capped at the end).
    struct Projection {
        double s = 0, distance = 0;
        std::size_t segment = 0;
    };
    Projection project(const Point2& p, bool openEnd = false) const;

private:
    std::vector<Point2> m_points;
    std::vector<double> m_cumulative;
};

}  // namespace rockslide
