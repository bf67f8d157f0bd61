#pragma once
// The next step's kick and drift that the force pass does per block once its forces are
// complete (Simulation::Impl::kickDrift with the deferred kick), for the free particles, in
// AVX2 lanes where the CPU has them.
#include <cstdint>

#include "dem/Types.hpp"

namespace rockslide::dem::detail {

struct KickArrays {
    const std::uint8_t* flags;
    const double *invM, *invI;
    const Vec3 *f, *t, *xRef;  // force, torque, position at the last list build
    double* posr;              // x, y, z, r per particle
    double* motion;            // vx, vy, vz, wx, wy, wz and two doubles of padding per particle
};

// The bounds of the displacements since the last list build: the largest squared one and the
// box of them all (run()'s rebuild test).
struct DriftBounds {
    double max2;
    double lo[3], hi[3];
};

// Kicks and drifts particles i0, i0 + 1, ... while they are free (no flag set) and below i1:
// v += h/m f twice, x += dt v, w += h/I t twice (h = dt/2), and widens b by each one's
// displacement. Returns the first particle not done: i1, a particle with a flag, or i0 where
// the CPU has no AVX2 (the caller does those in the scalar form). The same IEEE operations in
// the same order as the scalar form, so the same bits. i1 must be below the arrays' last
// particle: the loads of f, t and xRef read one double past the particle's Vec3.
std::int64_t kickDriftFree(const KickArrays& a, std::int64_t i0, std::int64_t i1, double dt, DriftBounds& b);

}  // namespace rockslide::dem::detail
