#pragma once
// The paper's velocity frame (Table 3): +Y at azimuth a (clockwise from north), +X at a + 90 deg
// (right-handed with Z up), and the simulation's local frame (x east, y north, z up).
#include <array>

#include "dem/Types.hpp"

namespace rockslide {

dem::Vec3 paperToLocal(const dem::Vec3& v, double yAzimuthDeg);
dem::Vec3 localToPaper(const dem::Vec3& v, double yAzimuthDeg);
// paperToLocal of an [X, Y, Z] triple, as east/north/up.
std::array<double, 3> paperToEastNorthUp(const std::array<double, 3>& v, double yAzimuthDeg);

}  // namespace rockslide
