#pragma once
// The contact law on plain doubles, branch-free, shared by the pair kernel and the wall
// contacts (one SIMD lane per contact, dem/PairKernel.cpp).
//
// Per contact (n the unit normal towards sphere i, overlap delta, relative velocity of the
// contact point v = v_i - v_j - (l_i w_i + l_j w_j) x n):
//   normal   Fn = Fe(delta) - c_n v_n,  linear Fe = kn delta, Hertz Fe = 4/3 E* sqrt(R*) delta^1.5
//   shear    Fs <- rotate(Fs) - k_t v_t dt  (incremental, PFC / Cundall & Strack 1979),
//            k_t = ks (linear) or 8 G* sqrt(R* delta) (Mindlin 1949 no-slip);
//            if |Fs| > mu |Fn|: Fs = mu |Fn| Fs/|Fs| (sliding, no dashpot), else Ft = Fs - c_t v_t.
//   damping  c = cSqrt sqrt(m* k) + cMass m*, k = kn (linear) or S_n = 2 E* sqrt(R* delta) (Hertz).
// Both sides of every condition are computed and one is selected, so the compiler can run
// many contacts at once in vector registers. Each value is the same IEEE operation sequence
// as the branching form (dot products left to right, as Eigen's Vector3d::dot), so the
// result does not depend on whether the loop ran in SIMD or scalar code, nor on the width.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/Types.hpp"

namespace rockslide::dem {

// A contact law reduced to the coefficients the kernels use.
//  Normal elastic force: linear  Fe = kn delta;  Hertz  Fe = kh sqrt(delta) delta,
//  kh = 4/3 E* sqrt(R*). Damping coefficient c = cSqrt sqrt(m* k) + cMass m*, where k is kn
//  (linear) or the tangent stiffness S_n = 2 E* sqrt(R* delta) (Hertz); likewise for shear.
struct CompiledLaw {
    bool hertz = false;
    double kn = 0.0, ks = 0.0;  // linear
    double eStar = 0.0, gStar = 0.0;
    double mu = 0.0;
    double cSqrtN = 0.0, cMassN = 0.0;
    double cSqrtT = 0.0, cMassT = 0.0;
    double muR = 0.0;  // rolling resistance coefficient (0 = free rolling)
};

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
    double fricA, fricB;  // friction tally: -= fricA, then -= fricB (0 when sticking)
    double damp;          // damping tally: += damp
};

template <bool Hertz>
[[gnu::always_inline]] inline void contactLaw(const CompiledLaw& law, const ContactIn& in,
                                              double dt, ContactOut& out) {
    const double nx = in.nx, ny = in.ny, nz = in.nz;
    const double vn = in.vx * nx + in.vy * ny + in.vz * nz;
    const double vtx = in.vx - vn * nx, vty = in.vy - vn * ny, vtz = in.vz - vn * nz;
    double fe, kn, kt;
    if constexpr (Hertz) {
        const double sq = std::sqrt(in.rEff * in.delta);
        fe = (4.0 / 3.0) * law.eStar * sq * in.delta;
        kn = 2.0 * law.eStar * sq;
        kt = 8.0 * law.gStar * sq;
    } else {
        fe = law.kn * in.delta;
        kn = law.kn;
        kt = law.ks;
    }
    const double cnRoot = law.cSqrtN * std::sqrt(in.meff * kn);
    const double cn = (law.cSqrtN != 0.0 ? cnRoot : 0.0) + law.cMassN * in.meff;
    const double fn = fe - cn * vn;
    // Keep the shear force in the current tangent plane (rigid rotation of the contact):
    // remove its normal part and restore its length.
    double sx = in.sx, sy = in.sy, sz = in.sz;
    const double fs2 = sx * sx + sy * sy + sz * sz;
    const double fsn = sx * nx + sy * ny + sz * nz;
    const bool rotate = (fs2 > 0.0) & (fsn != 0.0);
    const double p2 = fs2 - fsn * fsn;  // |fs - (fs.n) n|^2 for a unit n
    const bool rescale = rotate & (p2 > 0.0);
    const double scale = std::sqrt(fs2 / p2);
    const double rx = sx - fsn * nx, ry = sy - fsn * ny, rz = sz - fsn * nz;
    const double qx = rx * scale, qy = ry * scale, qz = rz * scale;
    sx = rescale ? qx : (rotate ? rx : sx);
    sy = rescale ? qy : (rotate ? ry : sy);
    sz = rescale ? qz : (rotate ? rz : sz);
    const double ktdt = kt * dt;
    sx -= ktdt * vtx;
    sy -= ktdt * vty;
    sz -= ktdt * vtz;
    const double lim = law.mu * std::abs(fn);
    const double fsn2 = sx * sx + sy * sy + sz * sz;
    const bool slide = fsn2 > lim * lim;
    // Sliding: Fs = mu |Fn| Fs/|Fs|; friction dissipates the work of the tangential force on
    // the relative motion less what the shear spring stored:
    //   D = -Ft.vt dt - (|Fs'|^2 - |Fs|^2) / (2 kt).
    const double cut = lim / std::sqrt(fsn2);
    const double gx = sx * cut, gy = sy * cut, gz = sz * cut;
    // Sticking: Ft = Fs - c_t v_t.
    const double ctRoot = law.cSqrtT * std::sqrt(in.meff * kt);
    const double ct = (law.cSqrtT != 0.0 ? ctRoot : 0.0) + law.cMassT * in.meff;
    const double fnDamp = cn * vn * vn;
    const double vt2 = vtx * vtx + vty * vty + vtz * vtz;
    const double hx = sx - ct * vtx, hy = sy - ct * vty, hz = sz - ct * vtz;
    const double ftx = slide ? gx : hx, fty = slide ? gy : hy, ftz = slide ? gz : hz;
    out.sx = slide ? gx : sx;
    out.sy = slide ? gy : sy;
    out.sz = slide ? gz : sz;
    const double work = (gx * vtx + gy * vty + gz * vtz) * dt;
    const double stored = (lim * lim - fs2) / (2.0 * kt);
    out.fricA = slide ? work : 0.0;
    out.fricB = (slide & (kt > 0.0)) ? stored : 0.0;
    const double dampSlide = fnDamp * dt, dampStick = (fnDamp + ct * vt2) * dt;
    out.damp = slide ? dampSlide : dampStick;
    out.fx = fn * nx + ftx;
    out.fy = fn * ny + fty;
    out.fz = fn * nz + ftz;
    out.tx = ny * ftz - nz * fty;
    out.ty = nz * ftx - nx * ftz;
    out.tz = nx * fty - ny * ftx;
}

// Rolling resistance, constant directional torque ("type A" of Ai, Chen, Rotter & Ooi 2011,
// Powder Technol. 206, 269, eq. 5; Zhou et al. 1999):
//   M_i = -mu_r R* |Fn| w_roll / |w_roll|,  w_roll = (w_i - w_j) - ((w_i - w_j).n) n,
// the torque on sphere i (sphere j gets -M_i; a wall: w_j = 0). Only the rolling part of the
// relative spin is resisted (twisting about n is not). On its own this torque flips sign every
// step once w_roll is near zero (the known oscillation of type A at rest); so it is capped at
// the torque that brings w_roll to zero within one step, |M| <= |w_roll| / (dt (1/I_i + 1/I_j)),
// and never reverses the relative rolling. What remains at rest is a creep of the order of the
// step's own increment, |w_roll| ~ dt x (the unbalanced torque) / I, not an oscillation.
// Writes M_i and the dissipated work M.w_roll dt (>= 0), both 0 if w_roll = 0.
[[gnu::always_inline]] inline void rollingLaw(double muR, double rEff, double fn, double nx,
                                              double ny, double nz, double wx, double wy, double wz,
                                              double invInertiaSum, double dt, double& mx,
                                              double& my, double& mz, double& dissipated) {
    const double wn = wx * nx + wy * ny + wz * nz;
    const double rx = wx - wn * nx, ry = wy - wn * ny, rz = wz - wn * nz;
    const double w = std::sqrt(rx * rx + ry * ry + rz * rz);
    const double cap = w / (dt * invInertiaSum);
    const double full = muR * rEff * std::abs(fn);
    const double m = cap < full ? cap : full;
    const double s = -m / w;
    const double sx = s * rx, sy = s * ry, sz = s * rz, work = m * w * dt;
    const bool rolling = w != 0.0;
    mx = rolling ? sx : 0.0;
    my = rolling ? sy : 0.0;
    mz = rolling ? sz : 0.0;
    dissipated = rolling ? work : 0.0;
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
        FricA, FricB, FricC,  // friction tally: -= A, -= B, += C (rolling)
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
template <bool Hertz, bool Rolling>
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
    contactLaw<Hertz>(law, in, dt, o);
    auto put = [out, cap, c](PairBatch::Field f, double v) { out[f * cap + c] = v; };
    put(PairBatch::Sx, o.sx);
    put(PairBatch::Sy, o.sy);
    put(PairBatch::Sz, o.sz);
    put(PairBatch::Fx, o.fx);
    put(PairBatch::Fy, o.fy);
    put(PairBatch::Fz, o.fz);
    put(PairBatch::FricA, o.fricA);
    put(PairBatch::FricB, o.fricB);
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
        put(PairBatch::FricC, roll ? diss : 0.0);
    } else {  // no law resists rolling
        put(PairBatch::Tix, tix);
        put(PairBatch::Tiy, tiy);
        put(PairBatch::Tiz, tiz);
        put(PairBatch::Tjx, tjx);
        put(PairBatch::Tjy, tjy);
        put(PairBatch::Tjz, tjz);
        put(PairBatch::FricC, 0.0);
    }
}

// Contact c with its inputs read in place (one contact at a time: the pair pass when linear
// and Hertz laws are mixed, and the tests' reference).
template <bool Hertz, bool Rolling>
[[gnu::always_inline]] inline void pairContact(const PairSource& src, double* out, std::int64_t cap,
                                               std::int64_t c, const CompiledLaw& law, double dt) {
    pairContactIn<Hertz, Rolling>(gatherPair<Rolling>(src, c), out, cap, c, law, dt);
}

// Stages the inputs of contacts [0, n) into st (PairIn::kFields arrays, cap apart): the same
// values as gatherPair, four contacts at a time from whole records where the CPU has AVX2.
void stagePairs(const PairSource& src, std::int64_t n, bool rolling, double* st, std::int64_t cap);

// The wall contacts of a block of particles: the contact law's inputs and results in one
// array per field (cap apart), each contact's lever arm and law, grouped by particle in the
// order they were added.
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
    void add(const ContactIn& in, double lever, std::int32_t law) {
        if (m_n == m_cap) grow();
        const auto v = std::bit_cast<std::array<double, kIn>>(in);
        for (int f = 0; f < kIn; ++f) m_in[f * m_cap + m_n] = v[f];
        m_lever[m_n] = lever;
        m_law[m_n] = law;
        m_first.back() = static_cast<std::int32_t>(++m_n);
    }
    // The law of each contact (laws[law]), in SIMD lanes when they all share one.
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
    std::int32_t law(std::int64_t c) const { return m_law[c]; }
    std::size_t bytes() const {
        return sizeof(double) * (m_in.capacity() + m_out.capacity() + m_lever.capacity()) +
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
        m_law.resize(static_cast<std::size_t>(cap));
        m_cap = cap;
    }
    std::vector<double> m_in, m_out, m_lever;
    std::vector<std::int32_t> m_law, m_part, m_first;
    std::int64_t m_cap = 0, m_n = 0;
};

// The contact law over n contacts under one law: inputs in[f * cap + c] (ContactIn's fields in
// order), results out[f * cap + c] (ContactOut's), in SIMD lanes like pairKernel.
void wallKernel(const double* in, double* out, std::int64_t cap, std::int64_t n, const CompiledLaw& law,
                double dt);

// Runs pairContact over contacts [0, n) into batch, in SIMD lanes where the CPU has them
// (AVX-512, AVX2; chosen at run time). uniformLaw >= 0: every contact uses that law;
// otherwise each its own (src.law). hertz: the normal model of all of them; rolling: whether
// any law resists rolling (else src.invI is not read).
void pairKernel(const PairSource& src, std::int64_t n, const CompiledLaw* laws,
                std::int32_t uniformLaw, bool hertz, bool rolling, double dt, PairBatch& batch);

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
