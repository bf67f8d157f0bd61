#include "terrain/PaperFrame.hpp"

#include <cmath>
#include <numbers>

namespace rockslide {

namespace {
struct Axes {
    dem::Vec3 ex, ey;
};
Axes axes(double yAzimuthDeg) {
    const double a = yAzimuthDeg * std::numbers::pi / 180.0;
    return {dem::Vec3(std::cos(a), -std::sin(a), 0.0), dem::Vec3(std::sin(a), std::cos(a), 0.0)};
}
}  // namespace

dem::Vec3 paperToLocal(const dem::Vec3& v, double yAzimuthDeg) {
    const Axes e = axes(yAzimuthDeg);
    return e.ex * v.x() + e.ey * v.y() + dem::Vec3::UnitZ() * v.z();
}

std::array<double, 3> paperToEastNorthUp(const std::array<double, 3>& v, double yAzimuthDeg) {
    const dem::Vec3 l = paperToLocal(dem::Vec3(v[0], v[1], v[2]), yAzimuthDeg);
    return {l.x(), l.y(), l.z()};
}

dem::Vec3 localToPaper(const dem::Vec3& v, double yAzimuthDeg) {
    const Axes e = axes(yAzimuthDeg);
    return dem::Vec3(v.dot(e.ex), v.dot(e.ey), v.z());
}

}  // namespace rockslide
