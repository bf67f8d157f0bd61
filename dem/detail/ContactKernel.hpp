#pragma once
// The contact law on plain doubles, branch-free, shared by the pair kernel and the wall
// contacts (one SIMD lane per contact, dem/PairKernel.cpp): one normal and one tangential
// sub-model composed (dem/contact/SubModels.hpp), with viscous damping and rolling resistance.
//
// Per contact (n the unit normal towards sphere i, overlap delta, relative velocity of the
// contact point v = v_i - v_j - (l_i w_i + l_j w_j) x n):
//   normal   Fn = Fe(delta) - c_n v_n  (Fe, kn, k_t: the normal model, dem/contact/Normal*.hpp)
//   shear    the tangential model's spring with history capped at mu |Fn| (mu may depend on
//            the slip speed: dem/contact/Tangential*.hpp)
//   damping  c = cSqrt sqrt(m* k) + cMass m* (dem/contact/DampingViscous.hpp)
// Both sides of every condition are computed and one is selected, so the compiler can run
// many contacts at once in vector registers. Each value is the same IEEE operation sequence
// as the branching form (dot products left to right, as Eigen's Vector3d::dot), so the
// result does not depend on whether the loop ran in SIMD or scalar code, nor on the width.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "dem/Types.hpp"
#include "dem/contact/SubModels.hpp"

namespace rockslide::dem {

namespace detail {

struct ContactIn {
    double nx, ny, nz;  // unit normal, towards sphere i
    double delta;       // overlap (> 0)
    double rEff, meff;  // effective radius and mass
    double vx, vy, vz;  // velocity of i relative to the partner at the contact point
    double sx, sy, sz;  // shear force history on i
};

struct ContactOut {
    double fx, fy, fz;    // force on i
    double tx, ty, tz;    // n x Ft (torque on i is -lever * this)
    double sx, sy, sz;    // updated shear history
    double slideWork, springCap;  // sliding: the work of the capped tangential force on the relative motion, and
                                  // the shear spring's energy change at the cap (<= 0); 0 when sticking.
                                  // The friction tally: -= slideWork, then -= springCap
    double damp;          // damping tally: += damp
};

// The law of composition Model (contact::Composed<Normal, Tangential>) on one contact whose
// static friction coefficient is mu (the law's, or the contact's own: a wall triangle's).
template <class Model>
[[gnu::always_inline]] inline void contactLawOf(const CompiledLaw& law, const ContactIn& in, double mu, double dt,
                                                ContactOut& out) {
    using Normal = typename Model::Normal;
    using Tangential = typename Model::Tangential;
    const double nx = in.nx, ny = in.ny, nz = in.nz;
    const double vn = in.vx * nx + in.vy * ny + in.vz * nz;
    const double vtx = in.vx - vn * nx, vty = in.vy - vn * ny, vtz = in.vz - vn * nz;
    const contact::NormalResponse e = Normal::force(law, in.rEff, in.delta);
    const double cn = contact::DampingViscous::coefficient(law.cSqrtN, law.cMassN, in.meff, e.kn);
    const double fn = e.fe - cn * vn;
    const double ct = contact::DampingViscous::coefficient(law.cSqrtT, law.cMassT, in.meff, e.kt);
    const double vt2 = vtx * vtx + vty * vty + vtz * vtz;
    const contact::TangentialForce t = contact::historyShear<Tangential>(law, mu, nx, ny, nz, vtx, vty, vtz, vt2,
                                                                         in.sx, in.sy, in.sz, fn, e.kt, ct, dt);
    out.sx = t.sx;
    out.sy = t.sy;
    out.sz = t.sz;
    out.slideWork = t.slideWork;
    out.springCap = t.springCap;
    const double fnDamp = cn * vn * vn;
    const double dampSlide = fnDamp * dt, dampStick = (fnDamp + ct * vt2) * dt;
    out.damp = t.slide ? dampSlide : dampStick;
    out.fx = fn * nx + t.ftx;
    out.fy = fn * ny + t.fty;
    out.fz = fn * nz + t.ftz;
    out.tx = ny * t.ftz - nz * t.fty;
    out.ty = nz * t.ftx - nx * t.ftz;
    out.tz = nx * t.fty - ny * t.ftx;
}

// The linear or Hertz normal model with Coulomb friction at the law's mu.
template <bool Hertz>
using CoulombModel =
    contact::Composed<std::conditional_t<Hertz, contact::NormalHertz, contact::NormalLinear>, contact::TangentialCoulomb>;
template <bool Hertz>
[[gnu::always_inline]] inline void contactLaw(const CompiledLaw& law, const ContactIn& in, double dt, ContactOut& out) {
    contactLawOf<CoulombModel<Hertz>>(law, in, law.mu, dt, out);
}

// Rolling resistance: contact::RollingTypeA (dem/contact/RollingTypeA.hpp).
[[gnu::always_inline]] inline void rollingLaw(double muR, double rEff, double fn, double nx, double ny, double nz,
                                              double wx, double wy, double wz, double invInertiaSum, double dt,
                                              double& mx, double& my, double& mz, double& dissipated) {
    contact::RollingTypeA::torque(muR, rEff, fn, nx, ny, nz, wx, wy, wz, invInertiaSum, dt, mx, my, mz, dissipated);
}

// Where the pair kernel reads its inputs, in place: contact c is list slot k[c], of particles
// i[k] and j[k]; the rest is read through those indices (gathers in SIMD code).
struct PairSource {
    const std::int32_t *k, *i, *j;
    const double* posr;        // x, y, z, r per particle (4 doubles)
    const double* motion;      // vx, vy, vz, wx, wy, wz, -, - per particle (8 doubles)
    const double* invI;        // 1/I per particle (read only with rolling resistance)
    const double* shear;       // shear history per slot (3 doubles)
    const double* pairConst;   // m*, R* per slot (2 doubles)
    const std::uint16_t* law;  // compiled law per slot
};

// What the pair kernel writes, in structure-of-arrays form, one entry per contact.
struct PairBatch {
    // clang-format off
    enum Field : int {
        Sx, Sy, Sz,           // updated shear history
        Fx, Fy, Fz,           // force on i
        Tix, Tiy, Tiz,        // torque decrement of i
        Tjx, Tjy, Tjz,        // torque decrement of j
        SlideWork, SpringCap, RollLoss,  // friction tally: -= SlideWork, -= SpringCap, += RollLoss (rolling)
        Damp,                 // damping tally: += Damp
        kFields
    };
    // clang-format on
    std::vector<double> data;
    std::vector<double> staged;  // the contacts' inputs, PairIn::kFields arrays of cap (pairKernel)
    std::int64_t cap = 0;
    void reserve(std::int64_t n);
    double get(Field f, std::int64_t c) const {
        return data[static_cast<std::size_t>(f * cap + c)];
    }
};

// The inputs of one contact: centre difference x_i - x_j, radii, velocity difference
// v_i - v_j, both spins, m*, R*, the shear history and 1/I_i + 1/I_j (with rolling only).
struct PairIn {
    enum Field : int {
        Dx, Dy, Dz, Ri, Rj, Dvx, Dvy, Dvz, Wix, Wiy, Wiz, Wjx, Wjy, Wjz, Meff, Reff, Sx, Sy, Sz, InvI, kFields
    };
    double v[kFields];
};

inline void PairBatch::reserve(std::int64_t n) {
    if (n <= cap) return;
    cap = (n + 63) / 64 * 64;
    data.assign(static_cast<std::size_t>(cap * kFields), 0.0);
    staged.assign(static_cast<std::size_t>(cap * PairIn::kFields), 0.0);
}

// Contact c's inputs read in place (base[index] form: what the compiler turns into gathers).
template <bool Rolling>
[[gnu::always_inline]] inline PairIn gatherPair(const PairSource& src, std::int64_t c) {
    const std::int32_t k = src.k[c], i = src.i[k], j = src.j[k];
    const double* p = src.posr;
    const double* q = src.motion;
    PairIn g;
    g.v[PairIn::Dx] = p[4 * i] - p[4 * j];
    g.v[PairIn::Dy] = p[4 * i + 1] - p[4 * j + 1];
    g.v[PairIn::Dz] = p[4 * i + 2] - p[4 * j + 2];
    g.v[PairIn::Ri] = p[4 * i + 3];
    g.v[PairIn::Rj] = p[4 * j + 3];
    g.v[PairIn::Dvx] = q[8 * i] - q[8 * j];
    g.v[PairIn::Dvy] = q[8 * i + 1] - q[8 * j + 1];
    g.v[PairIn::Dvz] = q[8 * i + 2] - q[8 * j + 2];
#pragma GCC unroll 3
    for (int a = 0; a < 3; ++a) {
        g.v[PairIn::Wix + a] = q[8 * i + 3 + a];
        g.v[PairIn::Wjx + a] = q[8 * j + 3 + a];
        g.v[PairIn::Sx + a] = src.shear[3 * k + a];
    }
    g.v[PairIn::Meff] = src.pairConst[2 * k];
    g.v[PairIn::Reff] = src.pairConst[2 * k + 1];
    g.v[PairIn::InvI] = Rolling ? src.invI[i] + src.invI[j] : 0.0;
    return g;
}

// Contact c's inputs from the staged arrays (one per field, cap apart).
[[gnu::always_inline]] inline PairIn stagedPair(const double* st, std::int64_t cap, std::int64_t c) {
    PairIn g;
#pragma GCC unroll 32
    for (int f = 0; f < PairIn::kFields; ++f) g.v[f] = st[f * cap + c];
    return g;
}

// Contact c from its inputs: geometry (normal, overlap, contact point velocity), the law, the
// torques with their lever arms r - delta/2, and rolling resistance (Rolling: some law has it).
template <class Model, bool Rolling>
[[gnu::always_inline]] inline void pairContactIn(const PairIn& g, double* out, std::int64_t cap,
                                                 std::int64_t c, const CompiledLaw& law, double dt) {
    const double dx = g.v[PairIn::Dx], dy = g.v[PairIn::Dy], dz = g.v[PairIn::Dz];
    const double ri = g.v[PairIn::Ri], rj = g.v[PairIn::Rj];
    // The same expression as the list filter's, so a pair it kept has a positive overlap.
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double dist = std::sqrt(d2);
    const double inv = 1.0 / dist;
    const bool apart = dist > 0.0;
    const double ux = dx * inv, uy = dy * inv, uz = dz * inv;
    ContactIn in;
    in.nx = apart ? ux : 0.0;
    in.ny = apart ? uy : 0.0;
    in.nz = apart ? uz : 1.0;
    in.delta = (ri + rj) - dist;
    const double h = 0.5 * in.delta;
    const double li = ri - h, lj = rj - h;
    const double wix = g.v[PairIn::Wix], wiy = g.v[PairIn::Wiy], wiz = g.v[PairIn::Wiz];
    const double wjx = g.v[PairIn::Wjx], wjy = g.v[PairIn::Wjy], wjz = g.v[PairIn::Wjz];
    const double ax = li * wix + lj * wjx, ay = li * wiy + lj * wjy, az = li * wiz + lj * wjz;
    in.vx = g.v[PairIn::Dvx] - (ay * in.nz - az * in.ny);
    in.vy = g.v[PairIn::Dvy] - (az * in.nx - ax * in.nz);
    in.vz = g.v[PairIn::Dvz] - (ax * in.ny - ay * in.nx);
    in.meff = g.v[PairIn::Meff];
    in.rEff = g.v[PairIn::Reff];
    in.sx = g.v[PairIn::Sx];
    in.sy = g.v[PairIn::Sy];
    in.sz = g.v[PairIn::Sz];
    ContactOut o;
    contactLawOf<Model>(law, in, law.mu, dt, o);
    auto put = [out, cap, c](PairBatch::Field f, double v) { out[f * cap + c] = v; };
    put(PairBatch::Sx, o.sx);
    put(PairBatch::Sy, o.sy);
    put(PairBatch::Sz, o.sz);
    put(PairBatch::Fx, o.fx);
    put(PairBatch::Fy, o.fy);
    put(PairBatch::Fz, o.fz);
    put(PairBatch::SlideWork, o.slideWork);
    put(PairBatch::SpringCap, o.springCap);
    put(PairBatch::Damp, o.damp);
    // n x Ft is the same seen from j (both factors change sign).
    const double tix = li * o.tx, tiy = li * o.ty, tiz = li * o.tz;
    const double tjx = lj * o.tx, tjy = lj * o.ty, tjz = lj * o.tz;
    if constexpr (Rolling) {
        double mx, my, mz, diss;
        const double fn = o.fx * in.nx + o.fy * in.ny + o.fz * in.nz;
        rollingLaw(law.muR, in.rEff, fn, in.nx, in.ny, in.nz, wix - wjx, wiy - wjy, wiz - wjz,
                   g.v[PairIn::InvI], dt, mx, my, mz, diss);
        const bool roll = law.muR > 0.0;  // torque +M on i, -M on j
        const double uix = tix - mx, uiy = tiy - my, uiz = tiz - mz;
        const double ujx = tjx + mx, ujy = tjy + my, ujz = tjz + mz;
        put(PairBatch::Tix, roll ? uix : tix);
        put(PairBatch::Tiy, roll ? uiy : tiy);
        put(PairBatch::Tiz, roll ? uiz : tiz);
        put(PairBatch::Tjx, roll ? ujx : tjx);
        put(PairBatch::Tjy, roll ? ujy : tjy);
        put(PairBatch::Tjz, roll ? ujz : tjz);
        put(PairBatch::RollLoss, roll ? diss : 0.0);
    } else {  // no law resists rolling
        put(PairBatch::Tix, tix);
        put(PairBatch::Tiy, tiy);
        put(PairBatch::Tiz, tiz);
        put(PairBatch::Tjx, tjx);
        put(PairBatch::Tjy, tjy);
        put(PairBatch::Tjz, tjz);
        put(PairBatch::RollLoss, 0.0);
    }
}

// Contact c with its inputs read in place (one contact at a time: the pair pass when the laws'
// sub-models differ, and the tests' reference).
template <class Model, bool Rolling>
[[gnu::always_inline]] inline void pairContactOf(const PairSource& src, double* out, std::int64_t cap,
                                                 std::int64_t c, const CompiledLaw& law, double dt) {
    pairContactIn<Model, Rolling>(gatherPair<Rolling>(src, c), out, cap, c, law, dt);
}
template <bool Hertz, bool Rolling>
[[gnu::always_inline]] inline void pairContact(const PairSource& src, double* out, std::int64_t cap,
                                               std::int64_t c, const CompiledLaw& law, double dt) {
    pairContactOf<CoulombModel<Hertz>, Rolling>(src, out, cap, c, law, dt);
}

// Stages the inputs of contacts [0, n) into st (PairIn::kFields arrays, cap apart): the same
// values as gatherPair, four contacts at a time from whole records where the CPU has AVX2.
void stagePairs(const PairSource& src, std::int64_t n, bool rolling, double* st, std::int64_t cap);

// The wall contacts of a block of particles: the contact law's inputs and results in one
// array per field (cap apart), each contact's lever arm, law and friction coefficient (mu < 0:
// the law's), grouped by particle in the order they were added.
class WallBatch {
public:
    static constexpr int kIn = sizeof(ContactIn) / sizeof(double);
    static constexpr int kOut = sizeof(ContactOut) / sizeof(double);
    void clear() {
        m_n = 0;
        m_part.clear();
        m_first.assign(1, 0);
    }
    // The contacts added next are particle li's (li: its index in the block).
    void beginParticle(std::int32_t li) {
        m_part.push_back(li);
        m_first.push_back(static_cast<std::int32_t>(m_n));
    }
    void add(const ContactIn& in, double lever, std::int32_t law, double mu = -1.0) {
        if (m_n == m_cap) grow();
        const auto v = std::bit_cast<std::array<double, kIn>>(in);
        for (int f = 0; f < kIn; ++f) m_in[f * m_cap + m_n] = v[f];
        m_lever[m_n] = lever;
        m_mu[m_n] = mu;
        m_law[m_n] = law;
        m_first.back() = static_cast<std::int32_t>(++m_n);
    }
    // The law of each contact (laws[law]), in SIMD lanes: all at once when they share one law,
    // else each law's contacts together.
    void runLaws(const CompiledLaw* laws, double dt);
    std::int32_t particles() const { return static_cast<std::int32_t>(m_part.size()); }
    std::int32_t particle(std::int32_t p) const { return m_part[p]; }
    // Particle p's contacts are [first(p), first(p + 1)).
    std::int32_t first(std::int32_t p) const { return m_first[p]; }
    ContactIn in(std::int64_t c) const {
        std::array<double, kIn> v;
        for (int f = 0; f < kIn; ++f) v[f] = m_in[f * m_cap + c];
        return std::bit_cast<ContactIn>(v);
    }
    ContactOut out(std::int64_t c) const {
        std::array<double, kOut> v;
        for (int f = 0; f < kOut; ++f) v[f] = m_out[f * m_cap + c];
        return std::bit_cast<ContactOut>(v);
    }
    double lever(std::int64_t c) const { return m_lever[c]; }
    double mu(std::int64_t c) const { return m_mu[c]; }
    std::int32_t law(std::int64_t c) const { return m_law[c]; }
    std::size_t bytes() const {
        return sizeof(double) * (m_in.capacity() + m_out.capacity() + m_lever.capacity() + m_mu.capacity()) +
               sizeof(std::int32_t) * (m_law.capacity() + m_part.capacity() + m_first.capacity());
    }

private:
    void grow() {
        const std::int64_t cap = std::max<std::int64_t>(64, 2 * m_cap);
        std::vector<double> in(static_cast<std::size_t>(cap * kIn));
        for (int f = 0; f < kIn; ++f)
            for (std::int64_t c = 0; c < m_n; ++c) in[f * cap + c] = m_in[f * m_cap + c];
        m_in.swap(in);
        m_out.assign(static_cast<std::size_t>(cap * kOut), 0.0);
        m_lever.resize(static_cast<std::size_t>(cap));
        m_mu.resize(static_cast<std::size_t>(cap));
        m_law.resize(static_cast<std::size_t>(cap));
        m_cap = cap;
    }
    std::vector<double> m_in, m_out, m_lever, m_mu;
    std::vector<std::int32_t> m_law, m_part, m_first;
    std::int64_t m_cap = 0, m_n = 0;
    // runLaws' scratch when the laws differ: one law's contacts, gathered.
    std::vector<std::int64_t> m_group;
    std::vector<double> m_gIn, m_gOut, m_gMu;
    std::vector<std::uint8_t> m_done;
};

// The contact law over n contacts under one law: inputs in[f * cap + c] (ContactIn's fields in
// order), each contact's friction coefficient mu[c] (< 0: the law's), results out[f * cap + c]
// (ContactOut's), in SIMD lanes like pairKernel.
void wallKernel(const double* in, const double* mu, double* out, std::int64_t cap, std::int64_t n,
                const CompiledLaw& law, double dt);

// Runs pairContactOf over contacts [0, n) into batch, in SIMD lanes where the CPU has them
// (AVX-512, AVX2; chosen at run time). uniformLaw >= 0: every contact uses that law;
// otherwise each its own (src.law). normal, tangential: the sub-models of all of them
// (NormalModel, TangentialModel); rolling: whether any law resists rolling (else src.invI is
// not read).
void pairKernelComposed(const PairSource& src, std::int64_t n, const CompiledLaw* laws, std::int32_t uniformLaw,
                        std::uint8_t normal, std::uint8_t tangential, bool rolling, double dt, PairBatch& batch);
// The same with Coulomb friction, hertz: the normal model.
inline void pairKernel(const PairSource& src, std::int64_t n, const CompiledLaw* laws, std::int32_t uniformLaw,
                       bool hertz, bool rolling, double dt, PairBatch& batch) {
    pairKernelComposed(src, n, laws, uniformLaw, static_cast<std::uint8_t>(hertz ? NormalModel::Hertz : NormalModel::Linear),
                       static_cast<std::uint8_t>(TangentialModel::Coulomb), rolling, dt, batch);
}

// One touching pair's share of the second particle j, for the finish of j's block: the force
// on i (on j it is -f), j's torque decrement, and j's index in its block.
struct PairShare {
    Vec3 f, tj;
    std::int32_t j;
};

// Where a block's pair results go (sumPairResults).
struct PairSums {
    const std::int32_t *i, *j, *link;  // per list slot: the two particles and the slot's link
    std::int32_t* linkEnd;             // per link: where its next share goes
    PairShare* shares;
    double* shear;          // per list slot: the shear history (3 doubles)
    double *f, *t;          // the block's sums (3 doubles per particle, one more past the last)
    std::int64_t base;      // the block's first particle
    std::int32_t jMask;     // j's index in its block: j & jMask
    double tally[4][4];     // friction A, B, C and damping (PairBatch's), per lane: contact c in c % 4
};

// The results of contacts [0, n) of a batch (slots k[c], ascending i then j), in that order:
// i's force and torque summed into s.f, s.t, j's share appended to its link, the shear
// history stored, the tallies summed per lane. Four contacts' loads at a time in AVX2 where
// the CPU has it (simd), else one at a time: the same sums in the same order either way.
// n must be a multiple of 4 unless it is a block's last chunk (the lanes follow c % 4).
void sumPairResults(const PairBatch& batch, const std::int32_t* k, std::int64_t n, PairSums& s, bool simd = true);

// Which pairs of list entries [k0, k1) overlap now: |x_i - x_j| < r_i + r_j, from records of
// (x, y, z, r) per particle (posr, 4 doubles each). Writes code[k - k0] = touching now (bit 0)
// | touched at the last call but not now (bit 1: the history ends), and the new touching flag
// to touch[k]. Four entries at a time from transposed records where the CPU has AVX2 (chosen
// at run time), else one at a time; the same flags either way.
void touchingPairs(const double* posr, const std::int32_t* pairI, const std::int32_t* pairJ,
                   std::uint8_t* touch, std::int64_t k0, std::int64_t k1, std::uint8_t* code);

}  // namespace detail
}  // namespace rockslide::dem
