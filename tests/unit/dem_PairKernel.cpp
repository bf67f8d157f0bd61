// The pair contact kernel in SIMD lanes against the same contact law evaluated one contact at
// a time: the same bits for every output, over contacts that take every side of every
// condition (sticking and sliding, no shear history, history in the tangent plane, coincident
// centres, rolling and not, several laws, linear and Hertz); and the Coulomb and rolling
// limits hold.
#include <gtest/gtest.h>

#include <array>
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
[[gnu::noinline]] void oneContact(const detail::PairSource& src, double* out, std::int64_t cap,
                                  std::int64_t c, const CompiledLaw& law, double dt) {
    detail::pairContact<Hertz, true>(src, out, cap, c, law, dt);
}

std::vector<CompiledLaw> makeLaws(bool hertz) {
    std::vector<CompiledLaw> laws;
    for (int k = 0; k < 3; ++k) {
        ContactLaw law =
            hertz ? ContactLaw::hertzMindlin(7e10, 0.3, 7e10, 0.3, 0.3 + 0.1 * k, 0.5)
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

// n contacts, each of a kind chosen by its index, between particles and in list slots numbered
// out of order (the kernel reads them through indices).
struct Contacts {
    std::vector<double> posr, motion, invI;  // per particle
    std::vector<double> shear, pairConst;    // per slot
    std::vector<std::uint16_t> law;          // per slot
    std::vector<std::int32_t> i, j;          // per slot: its particles
    std::vector<std::int32_t> k;             // per contact: its slot
    detail::PairSource source() const {
        return {k.data(),    i.data(),     j.data(),         posr.data(), motion.data(),
                invI.data(), shear.data(), pairConst.data(), law.data()};
    }
};

Contacts makeContacts(std::int64_t n, bool hertz, std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Contacts s;
    const std::int64_t np = 2 * n;
    s.posr.assign(static_cast<std::size_t>(4 * np), 0.0);
    s.motion.assign(static_cast<std::size_t>(8 * np), 0.0);
    s.invI.assign(static_cast<std::size_t>(np), 0.0);
    s.shear.assign(static_cast<std::size_t>(3 * n), 0.0);
    s.pairConst.assign(static_cast<std::size_t>(2 * n), 0.0);
    s.law.assign(static_cast<std::size_t>(n), 0);
    s.i.assign(static_cast<std::size_t>(n), 0);
    s.j.assign(static_cast<std::size_t>(n), 0);
    for (std::int64_t c = 0; c < n; ++c) {  // slot of contact c, and its particles: permutations
        const auto k = static_cast<std::size_t>((c * 37) % n);
        s.k.push_back(static_cast<std::int32_t>(k));
        s.i[k] = static_cast<std::int32_t>((2 * c * 53) % np);
        s.j[k] = static_cast<std::int32_t>((2 * c * 53 + 1) % np);
    }
    for (std::int64_t c = 0; c < n; ++c) {
        const std::size_t k = static_cast<std::size_t>(s.k[c]),
                          i = static_cast<std::size_t>(s.i[k]),
                          j = static_cast<std::size_t>(s.j[k]);
        const double ri = 0.5 + 0.2 * u(rng), rj = 0.5 + 0.2 * u(rng);
        const double overlap = (hertz ? 1e-4 : 1e-2) * (1.5 + u(rng));
        double nx = u(rng), ny = u(rng), nz = u(rng);
        const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        nx /= len, ny /= len, nz /= len;
        const double dist = c % 17 == 3 ? 0.0 : ri + rj - overlap;  // coincident centres
        const double xi[3] = {100.0 * u(rng), 100.0 * u(rng), 100.0 * u(rng)};
        for (std::size_t a = 0; a < 3; ++a) {
            s.posr[4 * i + a] = xi[a];
            s.posr[4 * j + a] = xi[a] - dist * (a == 0 ? nx : a == 1 ? ny : nz);
        }
        s.posr[4 * i + 3] = ri;
        s.posr[4 * j + 3] = rj;
        for (std::size_t a = 0; a < 6; ++a) {
            s.motion[8 * i + a] = (a < 3 ? 3.0 : 2.0) * u(rng);
            // no relative rolling for every fifth contact
            s.motion[8 * j + a] =
                a >= 3 && c % 5 == 1 ? s.motion[8 * i + a] : (a < 3 ? 3.0 : 2.0) * u(rng);
        }
        // Shear history: none, in the tangent plane, or of a size that slides or sticks.
        const double scale = c % 3 == 0 ? 1e9 : 1e3;
        double sx = scale * u(rng), sy = scale * u(rng), sz = scale * u(rng);
        if (c % 7 == 0) sx = sy = sz = 0.0;
        if (c % 7 == 1) {
            const double sn = sx * nx + sy * ny + sz * nz;
            sx -= sn * nx, sy -= sn * ny, sz -= sn * nz;
        }
        s.shear[3 * k] = sx;
        s.shear[3 * k + 1] = sy;
        s.shear[3 * k + 2] = sz;
        const double mi = 1000.0 * (1.0 + 0.5 * u(rng)), mj = 1000.0 * (1.0 + 0.5 * u(rng));
        s.pairConst[2 * k] = mi * mj / (mi + mj);
        s.pairConst[2 * k + 1] = ri * rj / (ri + rj);
        s.invI[i] = 1.0 / (0.4 * mi * ri * ri);
        s.invI[j] = 1.0 / (0.4 * mj * rj * rj);
        s.law[k] = static_cast<std::uint16_t>(c % 3);
    }
    return s;
}

void expectSameBits(const PairBatch& a, const PairBatch& b, std::int64_t n) {
    for (int f = 0; f < F::kFields; ++f)
        for (std::int64_t c = 0; c < n; ++c) {
            const double x = a.get(static_cast<F>(f), c), y = b.get(static_cast<F>(f), c);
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
    const Contacts contacts = makeContacts(n, hertz, rng);
    const detail::PairSource src = contacts.source();
    // Every contact with its own law, then all with law 1.
    for (std::int32_t uniform : {-1, 1}) {
        PairBatch simd, scalar;
        detail::pairKernel(src, n, laws.data(), uniform, hertz, true, dt, simd);
        scalar.reserve(n);
        for (std::int64_t c = 0; c < n; ++c) {
            const CompiledLaw& law =
                laws[uniform >= 0 ? uniform : contacts.law[static_cast<std::size_t>(src.k[c])]];
            if (hertz)
                oneContact<true>(src, scalar.data.data(), scalar.cap, c, law, dt);
            else
                oneContact<false>(src, scalar.data.data(), scalar.cap, c, law, dt);
        }
        expectSameBits(simd, scalar, n);
        // Some contacts slide and some stick, and the Coulomb limit holds for all.
        int sliding = 0;
        for (std::int64_t c = 0; c < n; ++c) {
            auto at = [&](F f) { return simd.get(f, c); };
            const CompiledLaw& law =
                laws[uniform >= 0 ? uniform : contacts.law[static_cast<std::size_t>(src.k[c])]];
            const std::size_t i = static_cast<std::size_t>(src.i[src.k[c]]),
                              j = static_cast<std::size_t>(src.j[src.k[c]]);
            const double dx = contacts.posr[4 * i] - contacts.posr[4 * j];
            const double dy = contacts.posr[4 * i + 1] - contacts.posr[4 * j + 1];
            const double dz = contacts.posr[4 * i + 2] - contacts.posr[4 * j + 2];
            const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
            const double nx = dist > 0.0 ? dx / dist : 0.0, ny = dist > 0.0 ? dy / dist : 0.0,
                         nz = dist > 0.0 ? dz / dist : 1.0;
            const double fn = at(F::Fx) * nx + at(F::Fy) * ny + at(F::Fz) * nz;
            const double fs = std::hypot(at(F::Sx), at(F::Sy), at(F::Sz));
            EXPECT_LE(fs, law.mu * std::abs(fn) * (1.0 + 1e-12) + 1e-9) << "contact " << c;
            if (fs > 0.0 && std::abs(fs - law.mu * std::abs(fn)) <= 1e-9 * fs) {
                ++sliding;
            } else if (fs < law.mu * std::abs(fn) * (1.0 - 1e-9)) {  // sticking: no friction work
                EXPECT_EQ(at(F::SlideWork), 0.0) << "contact " << c;
                EXPECT_EQ(at(F::SpringCap), 0.0) << "contact " << c;
            }
            // Rolling work and damping work are never negative.
            EXPECT_GE(at(F::RollLoss), 0.0);
            EXPECT_GE(at(F::Damp), 0.0);
        }
        EXPECT_GT(sliding, n / 10);
        EXPECT_LT(sliding, n * 9 / 10);
    }
}

// The list filter (four entries at a time from transposed records where the CPU has AVX2)
// against the test written out for one entry: the same flags for every entry of every range
// (all remainders of four), for pairs just inside, exactly at and just outside touching
// distance, and the history codes (touching now; touched before but not now).
TEST(TouchingPairs, SameFlagsAsOneEntryAtATime) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    constexpr int nFree = 300, ne = 2003, np = nFree + 2 * (ne / 3 + 1);
    struct alignas(32) Rec {
        double x, y, z, r;
    };
    std::vector<Rec> posr(np);
    for (auto& p : posr) p = {50.0 * u(rng), 50.0 * u(rng), 50.0 * u(rng), 6.0 + 1.5 * (u(rng) + 1.0)};
    std::vector<std::int32_t> pi(ne), pj(ne);
    std::vector<std::uint8_t> was(ne);
    for (int k = 0; k < ne; ++k) {
        pi[k] = static_cast<std::int32_t>(rng() % nFree);
        pj[k] = static_cast<std::int32_t>(rng() % nFree);
        was[k] = static_cast<std::uint8_t>(rng() % 2);
    }
    // A third of the pairs, of particles of their own, at touching distance: just inside,
    // exactly at (by the same arithmetic) or just outside.
    for (int k = 0; k < ne; k += 3) {
        pi[k] = nFree + 2 * (k / 3);
        pj[k] = pi[k] + 1;
        Rec& b = posr[pj[k]];
        const Rec& a = posr[pi[k]];
        const double rs = a.r + b.r, s = rs * (1.0 + 1e-15 * static_cast<double>(static_cast<int>(rng() % 5) - 2));
        b.x = a.x + s;
        b.y = a.y;
        b.z = a.z;
    }
    auto reference = [&](int k) {
        const Rec &a = posr[pi[k]], &b = posr[pj[k]];
        const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z, rs = a.r + b.r;
        return static_cast<std::uint8_t>(dx * dx + dy * dy + dz * dz < rs * rs);
    };
    int touching = 0;
    for (int k = 0; k < ne; ++k) touching += reference(k);
    EXPECT_GT(touching, ne / 20);
    EXPECT_LT(touching, ne - ne / 20);
    for (int k0 : {0, 1, 2, 3, 5}) {
        for (int k1 : {k0, k0 + 1, k0 + 3, k0 + 4, k0 + 7, ne}) {
            std::vector<std::uint8_t> touch = was, code(static_cast<std::size_t>(ne), 0xff);
            detail::touchingPairs(&posr.data()->x, pi.data(), pj.data(), touch.data(), k0, k1, code.data());
            for (int k = 0; k < ne; ++k) {
                if (k < k0 || k >= k1) {
                    ASSERT_EQ(touch[k], was[k]) << "entry " << k << " outside [" << k0 << ", " << k1 << ")";
                    continue;
                }
                const std::uint8_t now = reference(k);
                ASSERT_EQ(touch[k], now) << "entry " << k;
                ASSERT_EQ(code[k - k0], now | ((was[k] && !now) ? 2 : 0)) << "entry " << k;
            }
            for (int c = k1 - k0; c < ne; ++c) ASSERT_EQ(code[c], 0xff) << "code written past the range";
        }
    }
}

// The wall contacts of a block: the law in SIMD lanes over all of them (one law), or one at a
// time (laws differ), gives the bits of contactLaw called on each; contacts stay grouped by
// particle in the order they were added.
TEST(WallBatch, SameBitsAsOneContactAtATime) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (bool hertz : {false, true}) {
        const std::vector<CompiledLaw> laws = makeLaws(hertz);
        for (bool mixed : {false, true}) {
            detail::WallBatch wb;
            wb.clear();
            std::vector<detail::ContactIn> ins;
            std::vector<std::int32_t> lawOf, owner;
            for (std::int32_t p = 0; p < 40; ++p) {
                wb.beginParticle(3 * p);
                const int nc = static_cast<int>(rng() % 4);  // 0 to 3 contacts
                for (int h = 0; h < nc; ++h) {
                    Vec3 n(u(rng), u(rng), u(rng));
                    n.normalize();
                    const bool history = rng() % 2;
                    const double sticky = rng() % 2 ? 1e-3 : 10.0;  // small or large shear history
                    detail::ContactIn in{n.x(), n.y(), n.z(), 1e-3 * (1.0 + u(rng)), 7.0 + u(rng), 3e6 * (1.5 + u(rng)),
                                         2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng),
                                         history ? sticky * 1e6 * u(rng) : 0.0, history ? sticky * 1e6 * u(rng) : 0.0,
                                         0.0};
                    const std::int32_t law = mixed ? static_cast<std::int32_t>(rng() % laws.size()) : 1;
                    wb.add(in, 0.5 * in.rEff, law);
                    ins.push_back(in);
                    lawOf.push_back(law);
                    owner.push_back(3 * p);
                }
            }
            ASSERT_GT(ins.size(), 40u);
            wb.runLaws(laws.data(), 1e-4);
            ASSERT_EQ(wb.particles(), 40);
            std::size_t c = 0;
            for (std::int32_t p = 0; p < wb.particles(); ++p) {
                EXPECT_EQ(wb.particle(p), 3 * p);
                for (std::int32_t q = wb.first(p); q < wb.first(p + 1); ++q, ++c) {
                    ASSERT_EQ(owner[c], 3 * p);
                    EXPECT_EQ(wb.law(q), lawOf[c]);
                    detail::ContactOut ref;
                    const CompiledLaw& law = laws[lawOf[c]];
                    if (law.hertz)
                        detail::contactLaw<true>(law, ins[c], 1e-4, ref);
                    else
                        detail::contactLaw<false>(law, ins[c], 1e-4, ref);
                    const detail::ContactOut got = wb.out(q);
                    const auto a = std::bit_cast<std::array<double, detail::WallBatch::kOut>>(got);
                    const auto e = std::bit_cast<std::array<double, detail::WallBatch::kOut>>(ref);
                    for (int f = 0; f < detail::WallBatch::kOut; ++f)
                        ASSERT_EQ(std::bit_cast<std::uint64_t>(a[f]), std::bit_cast<std::uint64_t>(e[f]))
                            << (hertz ? "Hertz" : "linear") << (mixed ? " mixed" : " one law") << " contact " << c
                            << " field " << f;
                }
            }
            EXPECT_EQ(c, ins.size());
        }
    }
}

// A block's pair results summed four contacts at a time (AVX2) and one at a time: the same
// bits in every sum, share, history and tally lane, with particles that take several
// contacts in a row, the block's last particle (its sums' fourth lane is past the block) and
// a count that is not a multiple of 4. Against a plain reference too, so both are right.
TEST(SumPairResults, SimdGivesTheBitsOfOneContactAtATime) {
    constexpr int kBlockN = 64, kSlots = 400, kOther = 3 * kBlockN;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    // Slots of the block's particles (ascending i), j anywhere; every third slot touches.
    std::vector<std::int32_t> si, sj, link, touching;
    for (int k = 0; k < kSlots; ++k) {
        si.push_back(kBlockN + k * kBlockN / kSlots);
        sj.push_back(static_cast<std::int32_t>(rng() % kOther));
        link.push_back(sj.back() / kBlockN);
        if (k % 3 != 1 || k == kSlots - 1) touching.push_back(k);
    }
    ASSERT_EQ(si[touching.back()], 2 * kBlockN - 1);  // the block's last particle has a contact
    const auto n = static_cast<std::int64_t>(touching.size());
    ASSERT_NE(n % 4, 0);
    PairBatch batch;
    batch.reserve(n);
    for (double& v : batch.data) v = 1e3 * u(rng);
    struct Out {
        std::vector<double> f, t, shear;
        std::vector<detail::PairShare> shares;
        std::vector<std::int32_t> linkEnd;
        detail::PairSums sums;
    };
    std::vector<double> f0(3 * (kBlockN + 1)), t0(3 * (kBlockN + 1));  // the sums before
    for (double& v : f0) v = u(rng);
    for (double& v : t0) v = u(rng);
    auto run = [&](bool simd) {
        Out o;
        o.f = f0;
        o.t = t0;
        o.shear.assign(3 * kSlots, -7.0);
        o.shares.assign(kSlots, {Vec3::Zero(), Vec3::Zero(), -1});
        o.linkEnd = {0, 130, 260};
        o.sums = {si.data(), sj.data(), link.data(), o.linkEnd.data(), o.shares.data(), o.shear.data(),
                  o.f.data(), o.t.data(), kBlockN, kBlockN - 1, {}};
        detail::sumPairResults(batch, touching.data(), n, o.sums, simd);
        return o;
    };
    const Out a = run(true);
    const Out b = run(false);
    auto same = [](const std::vector<double>& x, const std::vector<double>& y, const char* what) {
        ASSERT_EQ(x.size(), y.size());
        for (std::size_t q = 0; q < x.size(); ++q)
            ASSERT_EQ(std::bit_cast<std::uint64_t>(x[q]), std::bit_cast<std::uint64_t>(y[q])) << what << " " << q;
    };
    same(a.f, b.f, "force sums");
    same(a.t, b.t, "torque sums");
    same(a.shear, b.shear, "shear");
    EXPECT_EQ(a.linkEnd, b.linkEnd);
    for (int q = 0; q < kSlots; ++q) {
        EXPECT_EQ(a.shares[q].j, b.shares[q].j);
        for (int d = 0; d < 3; ++d) {
            EXPECT_EQ(a.shares[q].f[d], b.shares[q].f[d]);
            EXPECT_EQ(a.shares[q].tj[d], b.shares[q].tj[d]);
        }
    }
    for (int x = 0; x < 4; ++x)
        for (int l = 0; l < 4; ++l) EXPECT_EQ(a.sums.tally[x][l], b.sums.tally[x][l]) << x << " lane " << l;
    // The reference: each contact's results where they belong.
    std::vector<double> rf = f0, rt = t0;
    std::vector<std::int32_t> end = {0, 130, 260};
    std::vector<double> tally(4, 0.0);
    for (std::int64_t c = 0; c < n; ++c) {
        const int k = touching[c], li = si[k] - kBlockN;
        for (int d = 0; d < 3; ++d) {
            rf[3 * li + d] += batch.get(static_cast<PairBatch::Field>(F::Fx + d), c);
            rt[3 * li + d] -= batch.get(static_cast<PairBatch::Field>(F::Tix + d), c);
            ASSERT_EQ(a.shear[3 * k + d], batch.get(static_cast<PairBatch::Field>(F::Sx + d), c));
        }
        const detail::PairShare& sh = a.shares[end[link[k]]++];
        EXPECT_EQ(sh.j, sj[k] % kBlockN);
        EXPECT_EQ(sh.f.x(), batch.get(F::Fx, c));
        EXPECT_EQ(sh.tj.z(), batch.get(F::Tjz, c));
        tally[c % 4] += batch.get(F::Damp, c);
    }
    same(a.f, rf, "force sums against the reference");
    same(a.t, rt, "torque sums against the reference");
    for (int l = 0; l < 4; ++l) EXPECT_EQ(a.sums.tally[3][l], tally[l]);
    EXPECT_EQ(a.shear[3], -7.0);  // slot 1 does not touch: its history is left alone
}

INSTANTIATE_TEST_SUITE_P(LinearAndHertz, PairKernelTest, testing::Values(false, true),
                         [](const testing::TestParamInfo<bool>& p) {
                             return p.param ? "Hertz" : "Linear";
                         });

}  // namespace
}  // namespace rockslide::dem
