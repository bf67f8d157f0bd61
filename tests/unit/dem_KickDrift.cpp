// The force pass's fused kick and drift in SIMD lanes (detail::kickDriftFree) against the
// scalar form, operation for operation: the same bits for velocities, spins, positions and
// the displacement bounds; radii and padding untouched; it stops at the first particle with a
// flag (fixed, not rotating) and at its end.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "dem/detail/KickDrift.hpp"

namespace rockslide::dem {
namespace {

struct Particles {
    std::vector<std::uint8_t> flags;
    std::vector<double> invM, invI, posr, motion;
    std::vector<Vec3> f, t, xRef;
    detail::KickArrays arrays() {
        return {flags.data(), invM.data(), invI.data(), f.data(), t.data(), xRef.data(), posr.data(), motion.data()};
    }
};

Particles makeParticles(int n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Particles p;
    for (int i = 0; i < n; ++i) {
        p.flags.push_back(0);
        p.invM.push_back(1e-7 * (1.5 + u(rng)));
        p.invI.push_back(1e-9 * (1.5 + u(rng)));
        p.f.emplace_back(1e8 * u(rng), 1e8 * u(rng), -1e8 + 1e7 * u(rng));
        p.t.emplace_back(1e9 * u(rng), 1e9 * u(rng), 1e9 * u(rng));
        const Vec3 x(300.0 * u(rng), 200.0 + 200.0 * u(rng), 100.0 + 50.0 * u(rng));
        p.xRef.push_back(x + Vec3(u(rng), u(rng), u(rng)));
        for (int k = 0; k < 3; ++k) p.posr.push_back(x[k]);
        p.posr.push_back(6.0 + 1.5 * (1.0 + u(rng)));  // radius
        for (int k = 0; k < 6; ++k) p.motion.push_back(30.0 * u(rng));
        p.motion.push_back(1234.5);  // padding: must stay as it is
        p.motion.push_back(-6789.0);
    }
    return p;
}

// The scalar form (Simulation::Impl::kickDrift with the deferred kick, then widenDrift).
void scalarKickDrift(Particles& p, int i, double dt, detail::DriftBounds& b) {
    double* m = p.motion.data() + 8 * i;
    double* x = p.posr.data() + 4 * i;
    const double hm = 0.5 * dt * p.invM[i];
    Vec3 v(m[0], m[1], m[2]);
    v += hm * p.f[i];
    v += hm * p.f[i];
    const Vec3 pos = Vec3(x[0], x[1], x[2]) + dt * v;
    const double hi = 0.5 * dt * p.invI[i];
    Vec3 w(m[3], m[4], m[5]);
    w += hi * p.t[i];
    w += hi * p.t[i];
    for (int k = 0; k < 3; ++k) m[k] = v[k], m[3 + k] = w[k], x[k] = pos[k];
    const Vec3 d = pos - p.xRef[i];
    b.max2 = std::max(b.max2, d.squaredNorm());
    for (int k = 0; k < 3; ++k) {
        b.lo[k] = std::min(b.lo[k], d[k]);
        b.hi[k] = std::max(b.hi[k], d[k]);
    }
}

bool avx2() {
#if defined(__x86_64__) && defined(__GNUC__)
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

void expectSameBits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(b[k])) << what << " [" << k << "]";
}

TEST(KickDrift, SimdLanesGiveTheBitsOfTheScalarForm) {
    if (!avx2()) GTEST_SKIP() << "no AVX2 on this CPU: the scalar form runs alone";
    const int n = 257;
    const double dt = 7.0157e-4;
    Particles simd = makeParticles(n, 42), ref = simd;
    constexpr double kInf = 1e300;
    detail::DriftBounds bs{0.0, {kInf, kInf, kInf}, {-kInf, -kInf, -kInf}}, br = bs;
    const std::int64_t end = n - 1;  // the last particle is never given (its loads read past it)
    EXPECT_EQ(detail::kickDriftFree(simd.arrays(), 0, end, dt, bs), end);
    for (int i = 0; i < end; ++i) scalarKickDrift(ref, i, dt, br);
    expectSameBits(simd.motion, ref.motion, "motion");
    expectSameBits(simd.posr, ref.posr, "posr");
    EXPECT_EQ(std::bit_cast<std::uint64_t>(bs.max2), std::bit_cast<std::uint64_t>(br.max2));
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(bs.lo[k], br.lo[k]);
        EXPECT_EQ(bs.hi[k], br.hi[k]);
    }
    EXPECT_GT(bs.max2, 0.0);
}

TEST(KickDrift, StopsAtAParticleWithAFlagAndAtItsEnd) {
    if (!avx2()) GTEST_SKIP() << "no AVX2 on this CPU: the scalar form runs alone";
    const double dt = 1e-3;
    Particles p = makeParticles(40, 7);
    p.flags[17] = 2;  // not rotating
    const std::vector<double> before = p.motion;
    detail::DriftBounds b{0.0, {1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
    EXPECT_EQ(detail::kickDriftFree(p.arrays(), 3, 30, dt, b), 17);
    for (int i = 0; i < 40; ++i) {
        const bool moved = i >= 3 && i < 17;
        EXPECT_EQ(p.motion[8 * i] != before[8 * i], moved) << "particle " << i;
    }
    EXPECT_EQ(detail::kickDriftFree(p.arrays(), 18, 30, dt, b), 30);
    EXPECT_EQ(p.motion[8 * 30], before[8 * 30]);
}

}  // namespace
}  // namespace rockslide::dem
