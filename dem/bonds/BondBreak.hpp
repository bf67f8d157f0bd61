#pragma once
// One parallel-bond failure event, recorded when the bond breaks.
#include <cstdint>

#include "dem/Types.hpp"

namespace rockslide::dem {

enum class BondMode : std::int32_t { Intact = 0, Tension = 1, Shear = 2 };

struct BondBreak {
    std::int64_t bond = -1;  // index into the bond list
    double time = 0.0;       // s
    Vec3 position = Vec3::Zero();  // bond centre at the break, m
    BondMode mode = BondMode::Intact;
};

}  // namespace rockslide::dem
