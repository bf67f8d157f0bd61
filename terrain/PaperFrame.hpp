#pragma once
// The paper's velocity frame (Table 3): +Y at azimuth a (clockwise from north), +X at a + 90 deg
// (right-handed with Z up), and the simulation's local frame (x east, y north, z up).
#include "dem/Types.hpp"

namespace rockslide {

dem::Vec3 paperToLocal(const dem::Vec3& v, double yAzimuthDeg);
dem::Vec3 localToPaper(const dem::Vec3& v, double yAzimuthDeg);

}  // namespace rockslide
