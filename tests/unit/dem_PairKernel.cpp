// The pair contact kernel in SIMD lanes against the same contact law evaluated one contact at
// a time: the same bits for every output, over contacts that take every side of every
// condition (sticking and sliding, no shear history, history in the tangent plane, coincident
// centres, rolling and not, several laws, linear and Hertz); and the Coulomb and rolling
// limits hold.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "dem/ContactLaw.hpp"
#include "dem/detail/ContactKernel.hpp"
#include "dem/detail/SimulationImpl.hpp"

namespace rockslide::dem {
namespace {

using detail::PairBatch;
using F = PairBatch::Field;

// One contact, out of line: no loop for the compiler to run in SIMD lanes.
template <bool Hertz>
[[gnu::noinline]] void oneContact(double* d, std::int64_t cap, std::int64_t c, const CompiledLaw& law, double dt) {
    detail::pairContact<Hertz>(d, cap, c, law, dt);
}

std::vector<CompiledLaw> makeLaws(bool hertz) {
    std::vector<CompiledLaw> laws;
    for (int k = 0; k < 3; ++k) {
        ContactLaw law = hertz ? ContactLaw::hertzMindlin(7e10, 0.3, 7e10, 0.3, 0.3 + 0.1 * k, 0.5)
                               : ContactLaw::linear(2e8 * (k + 1), 1e8 * (k + 1), 0.35 + 0.1 * k, 0.3);
        if (k == 1) {  // mass-proportional damping, no shear damping, rolling resistance
            law.damping = DampingModel::MassProportional;
            law.dampingRate = 200.0;
            law.shearDamping = false;
            law.rollingFriction = 0.1;
        }
        if (k == 2) law.rollingFriction = 0.05;
        laws.push_back(detail::compileLaw(law));
    }
    return laws;
}

// A batch of n contacts, each of a kind chosen by its index.
PairBatch makeBatch(std::int64_t n, bool hertz, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    PairBatch b;
    b.reserve(n);
    double* d = b.data.data();
    const std::int64_t cap = b.cap;
    auto put = [&](F f, std::int64_t c, double v) { d[f * cap + c] = v; };
    for (std::int64_t c = 0; c < n; ++c) {
        const double ri = 0.5 + 0.2 * u(rng), rj = 0.5 + 0.2 * u(rng);
        const double overlap = (hertz ? 1e-4 : 1e-2) * (1.5 + u(rng));
        double nx = u(rng), ny = u(rng), nz = u(rng);
        const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        nx /= len, ny /= len, nz /= len;
        const double dist = c % 17 == 3 ? 0.0 : ri + rj - overlap;  // coincident centres
        put(F::Dx, c, dist * nx);
        put(F::Dy, c, dist * ny);
        put(F::Dz, c, dist * nz);
        put(F::Ri, c, ri);
        put(F::Rj, c, rj);
        for (F f : {F::Vx, F::Vy, F::Vz}) put(f, c, 3.0 * u(rng));
        for (F f : {F::Wix, F::Wiy, F::Wiz}) put(f, c, 2.0 * u(rng));
        for (F f : {F::Wjx, F::Wjy, F::Wjz}) put(f, c, c % 5 == 1 ? d[(f - 3) * cap + c] : 2.0 * u(rng));  // no rolling
        // Shear history: none, in the tangent plane, or of a size that slides or sticks.
        const double scale = c % 3 == 0 ? 1e9 : 1e3;
        double sx = scale * u(rng), sy = scale * u(rng), sz = scale * u(rng);
        if (c % 7 == 0) sx = sy = sz = 0.0;
        if (c % 7 == 1) {
            const double sn = sx * nx + sy * ny + sz * nz;
            sx -= sn * nx, sy -= sn * ny, sz -= sn * nz;
        }
        put(F::Sx, c, sx);
        put(F::Sy, c, sy);
        put(F::Sz, c, sz);
        const double mi = 1000.0 * (1.0 + 0.5 * u(rng)), mj = 1000.0 * (1.0 + 0.5 * u(rng));
        put(F::Meff, c, mi * mj / (mi + mj));
        put(F::REff, c, ri * rj / (ri + rj));
        put(F::InvI, c, 1.0 / (0.4 * mi * ri * ri) + 1.0 / (0.4 * mj * rj * rj));
        b.law[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(c % 3);
    }
    return b;
}

void expectSameBits(const PairBatch& a, const PairBatch& b, std::int64_t n) {
    for (int f = 0; f < F::kFields; ++f)
        for (std::int64_t c = 0; c < n; ++c) {
            const double x = a.data[static_cast<std::size_t>(f * a.cap + c)];
            const double y = b.data[static_cast<std::size_t>(f * b.cap + c)];
            ASSERT_EQ(std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y))
                << "field " << f << " contact " << c << ": " << x << " vs " << y;
        }
}

class PairKernelTest : public testing::TestWithParam<bool> {};

TEST_P(PairKernelTest, SimdLanesGiveTheBitsOfOneContactAtATime) {
    const bool hertz = GetParam();
    const auto laws = makeLaws(hertz);
    const double dt = hertz ? 1e-6 : 1e-4;
    std::mt19937_64 rng(hertz ? 7 : 11);
    const std::int64_t n = 203;  // not a multiple of any vector width: the remainder loop too
    const PairBatch input = makeBatch(n, hertz, rng);
    // Every law of its own, then all contacts with law 1.
    for (std::int32_t uniform : {-1, 1}) {
        PairBatch simd = input, scalar = input;
        detail::pairKernel(simd, n, laws.data(), uniform, hertz, dt);
        for (std::int64_t c = 0; c < n; ++c) {
            const CompiledLaw& law = laws[uniform >= 0 ? uniform : scalar.law[static_cast<std::size_t>(c)]];
            if (hertz)
                oneContact<true>(scalar.data.data(), scalar.cap, c, law, dt);
            else
                oneContact<false>(scalar.data.data(), scalar.cap, c, law, dt);
        }
        expectSameBits(simd, scalar, n);
        // Some contacts slide and some stick, and the Coulomb limit holds for all.
        int sliding = 0;
        for (std::int64_t c = 0; c < n; ++c) {
            auto at = [&](F f) { return simd.data[static_cast<std::size_t>(f * simd.cap + c)]; };
            const CompiledLaw& law = laws[uniform >= 0 ? uniform : simd.law[static_cast<std::size_t>(c)]];
            const double dx = at(F::Dx), dy = at(F::Dy), dz = at(F::Dz);
            const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
            const double nx = dist > 0.0 ? dx / dist : 0.0, ny = dist > 0.0 ? dy / dist : 0.0,
                         nz = dist > 0.0 ? dz / dist : 1.0;
            const double fn = at(F::Fx) * nx + at(F::Fy) * ny + at(F::Fz) * nz;
            const double fs = std::hypot(at(F::Sx), at(F::Sy), at(F::Sz));
            EXPECT_LE(fs, law.mu * std::abs(fn) * (1.0 + 1e-12) + 1e-9) << "contact " << c;
            if (fs > 0.0 && std::abs(fs - law.mu * std::abs(fn)) <= 1e-9 * fs) {
                ++sliding;
            } else if (fs < law.mu * std::abs(fn) * (1.0 - 1e-9)) {  // sticking: no friction work
                EXPECT_EQ(at(F::FricA), 0.0) << "contact " << c;
                EXPECT_EQ(at(F::FricB), 0.0) << "contact " << c;
            }
            // Rolling work and damping work are never negative.
            EXPECT_GE(at(F::FricC), 0.0);
            EXPECT_GE(at(F::Damp), 0.0);
        }
        EXPECT_GT(sliding, n / 10);
        EXPECT_LT(sliding, n * 9 / 10);
    }
}

INSTANTIATE_TEST_SUITE_P(LinearAndHertz, PairKernelTest, testing::Values(false, true),
                         [](const testing::TestParamInfo<bool>& p) { return p.param ? "Hertz" : "Linear"; });

}  // namespace
}  // namespace rockslide::dem
