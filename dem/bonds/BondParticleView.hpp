#pragma once
// A non-owning view of the particle arrays the bond kernel reads and adds into. Kept separate
// from the engine's Simulation so the bond physics can be tested on prescribed kinematics.
#include <cstddef>

#include "dem/Types.hpp"

namespace rockslide::dem {

struct BondParticleView {
    std::size_t count = 0;
    const Vec3* position = nullptr;         // m
    const Vec3* velocity = nullptr;         // m/s
    const Vec3* angularVelocity = nullptr;  // rad/s
    const double* radius = nullptr;         // m
    Vec3* force = nullptr;                  // N, added into
    Vec3* torque = nullptr;                 // N m, added into
};

}  // namespace rockslide::dem
