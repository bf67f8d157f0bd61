// The pair contact kernel over a batch of touching pairs, one SIMD lane per contact. Built
// for AVX-512, AVX2 and plain x86-64, the best one picked at load time (function
// multiversioning). Without fused multiply-add (-ffp-contract=off on this library) every
// version does the same IEEE operations per contact, so all of them give the same bits.
// Its inputs are first staged into one array per field, from whole particle records
// transposed four at a time (AVX2), and the list filter reads the records the same way; its
// results are summed into the block's accumulators and shares four contacts' loads at a time.
#include "dem/detail/ContactKernel.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstring>

namespace rockslide::dem::detail {
namespace {

template <class Model, bool Rolling>
[[gnu::always_inline]] inline void runBatch(const PairSource& src, std::int64_t n,
                                            const CompiledLaw* laws, std::int32_t uniformLaw,
                                            double dt, PairBatch& batch) {
    double* out = batch.data.data();
    const double* st = batch.staged.data();
    const std::int64_t cap = batch.cap;
    if (uniformLaw >= 0) {
        const CompiledLaw law = laws[uniformLaw];
#pragma omp simd
        for (std::int64_t c = 0; c < n; ++c)
            pairContactIn<Model, Rolling>(stagedPair(st, cap, c), out, cap, c, law, dt);
    } else {
#pragma omp simd
        for (std::int64_t c = 0; c < n; ++c)
            pairContactIn<Model, Rolling>(stagedPair(st, cap, c), out, cap, c, laws[src.law[src.k[c]]], dt);
    }
}

// The registered compositions, tried in turn (a chain of compares, inlined into each target
// clone of the kernels, so the SIMD loops are compiled for that clone's instruction set).
template <bool Rolling, class N, class... T>
[[gnu::always_inline]] inline bool runNormal(contact::ModelList<T...>, std::uint8_t normal, std::uint8_t tangential,
                                             const PairSource& src, std::int64_t n, const CompiledLaw* laws,
                                             std::int32_t uniformLaw, double dt, PairBatch& batch) {
    if (static_cast<std::uint8_t>(N::kId) != normal) return false;
    return ((static_cast<std::uint8_t>(T::kId) == tangential
                 ? (runBatch<contact::Composed<N, T>, Rolling>(src, n, laws, uniformLaw, dt, batch), true)
                 : false) ||
            ...);
}
template <bool Rolling, class... N>
[[gnu::always_inline]] inline void runComposed(contact::ModelList<N...>, std::uint8_t normal, std::uint8_t tangential,
                                               const PairSource& src, std::int64_t n, const CompiledLaw* laws,
                                               std::int32_t uniformLaw, double dt, PairBatch& batch) {
    (runNormal<Rolling, N>(contact::TangentialModels{}, normal, tangential, src, n, laws, uniformLaw, dt, batch) ||
     ...);
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void pairKernelComposed(const PairSource& src, std::int64_t n, const CompiledLaw* laws, std::int32_t uniformLaw,
                        std::uint8_t normal, std::uint8_t tangential, bool rolling, double dt, PairBatch& batch) {
    batch.reserve(n);
    stagePairs(src, n, rolling, batch.staged.data(), batch.cap);
    if (rolling)
        runComposed<true>(contact::NormalModels{}, normal, tangential, src, n, laws, uniformLaw, dt, batch);
    else
        runComposed<false>(contact::NormalModels{}, normal, tangential, src, n, laws, uniformLaw, dt, batch);
}

namespace {

// One list entry, the reference form of the filter.
[[gnu::always_inline]] inline void touchingOne(const double* posr, const std::int32_t* pairI,
                                               const std::int32_t* pairJ, std::uint8_t* touch,
                                               std::int64_t k, std::int64_t k0, std::uint8_t* code) {
    const std::int32_t i = pairI[k], j = pairJ[k];
    const double dx = posr[4 * i] - posr[4 * j], dy = posr[4 * i + 1] - posr[4 * j + 1],
                 dz = posr[4 * i + 2] - posr[4 * j + 2];
    const double rs = posr[4 * i + 3] + posr[4 * j + 3];
    const std::uint8_t now = dx * dx + dy * dy + dz * dz < rs * rs;
    const std::uint8_t was = touch[k];
    touch[k] = now;
    code[k - k0] = static_cast<std::uint8_t>(now | ((was & (now ^ 1)) << 1));
}

#if defined(__x86_64__) && defined(__GNUC__)
// Four records of 4 doubles (at base + stride * idx[l] + off), transposed:
// out[a] holds field a of the four.
__attribute__((target("avx2"))) inline void transpose4(const double* base, std::int64_t stride, std::int64_t off,
                                                       const std::int32_t* idx, __m256d out[4]) {
    const __m256d p0 = _mm256_loadu_pd(base + stride * idx[0] + off);
    const __m256d p1 = _mm256_loadu_pd(base + stride * idx[1] + off);
    const __m256d p2 = _mm256_loadu_pd(base + stride * idx[2] + off);
    const __m256d p3 = _mm256_loadu_pd(base + stride * idx[3] + off);
    const __m256d a = _mm256_unpacklo_pd(p0, p1), b = _mm256_unpackhi_pd(p0, p1);
    const __m256d c = _mm256_unpacklo_pd(p2, p3), d = _mm256_unpackhi_pd(p2, p3);
    out[0] = _mm256_permute2f128_pd(a, c, 0x20);
    out[1] = _mm256_permute2f128_pd(b, d, 0x20);
    out[2] = _mm256_permute2f128_pd(a, c, 0x31);
    out[3] = _mm256_permute2f128_pd(b, d, 0x31);
}

// Bit l of a 4-bit mask -> byte l (0 or 1) of a little-endian word.
constexpr std::uint32_t kSpread[16] = {0x00000000, 0x00000001, 0x00000100, 0x00000101, 0x00010000, 0x00010001,
                                       0x00010100, 0x00010101, 0x01000000, 0x01000001, 0x01000100, 0x01000101,
                                       0x01010000, 0x01010001, 0x01010100, 0x01010101};

// Four entries at once: each particle's record (x, y, z, r) is one 32-byte load, and four of
// them transposed give the four lanes' x, y, z and r (four loads and eight shuffles where a
// gather of the 16 doubles takes 16 loads and as many inserts). The arithmetic is the
// reference form's, operation for operation.
__attribute__((target("avx2"))) void touchingPairsAvx2(const double* posr, const std::int32_t* pairI,
                                                       const std::int32_t* pairJ, std::uint8_t* touch,
                                                       std::int64_t k0, std::int64_t k1, std::uint8_t* code) {
    std::int64_t k = k0;
    for (; k + 4 <= k1; k += 4) {
        __m256d pi[4], pj[4];  // x, y, z, r of the four first and second particles
        transpose4(posr, 4, 0, pairI + k, pi);
        transpose4(posr, 4, 0, pairJ + k, pj);
        const __m256d dx = _mm256_sub_pd(pi[0], pj[0]), dy = _mm256_sub_pd(pi[1], pj[1]),
                      dz = _mm256_sub_pd(pi[2], pj[2]);
        const __m256d rs = _mm256_add_pd(pi[3], pj[3]);
        const __m256d d2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                         _mm256_mul_pd(dz, dz));
        const int now = _mm256_movemask_pd(_mm256_cmp_pd(d2, _mm256_mul_pd(rs, rs), _CMP_LT_OQ));
        // The four flags as bytes 0/1 of one word (no carry crosses a byte below).
        const std::uint32_t now4 = kSpread[now];
        std::uint32_t was4;
        std::memcpy(&was4, touch + k, 4);
        const std::uint32_t code4 = now4 | ((was4 & (now4 ^ 0x01010101u)) << 1);
        std::memcpy(touch + k, &now4, 4);
        std::memcpy(code + (k - k0), &code4, 4);
    }
    for (; k < k1; ++k) touchingOne(posr, pairI, pairJ, touch, k, k0, code);
}
#endif

}  // namespace

void touchingPairs(const double* posr, const std::int32_t* pairI, const std::int32_t* pairJ, std::uint8_t* touch,
                   std::int64_t k0, std::int64_t k1, std::uint8_t* code) {
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) {
        touchingPairsAvx2(posr, pairI, pairJ, touch, k0, k1, code);
        return;
    }
#endif
    for (std::int64_t k = k0; k < k1; ++k) touchingOne(posr, pairI, pairJ, touch, k, k0, code);
}

namespace {

// Contact c's results: i's sums, j's share, the history, the tallies (lane c % 4).
void sumOne(const PairBatch& batch, const std::int32_t* kk, std::int64_t c, PairSums& s) {
    using F = PairBatch::Field;
    auto get = [&batch, c](F f) { return batch.get(f, c); };
    const std::int32_t k = kk[c];
    const std::int64_t li = s.i[k] - s.base;
    double* f = s.f + 3 * li;
    double* t = s.t + 3 * li;
    const double fx = get(F::Fx), fy = get(F::Fy), fz = get(F::Fz);
    f[0] += fx, f[1] += fy, f[2] += fz;
    t[0] -= get(F::Tix), t[1] -= get(F::Tiy), t[2] -= get(F::Tiz);
    s.shares[s.linkEnd[s.link[k]]++] = {Vec3(fx, fy, fz), Vec3(get(F::Tjx), get(F::Tjy), get(F::Tjz)),
                                        s.j[k] & s.jMask};
    double* h = s.shear + 3 * k;
    h[0] = get(F::Sx), h[1] = get(F::Sy), h[2] = get(F::Sz);
    const int lane = static_cast<int>(c & 3);
    s.tally[0][lane] += get(F::SlideWork);
    s.tally[1][lane] += get(F::SpringCap);
    s.tally[2][lane] += get(F::RollLoss);
    s.tally[3][lane] += get(F::Damp);
}

#if defined(__x86_64__) && defined(__GNUC__)
// Three arrays' four lanes (x of contacts 0-3, y, z) -> out[q] = (x, y, z, z) of contact q.
__attribute__((target("avx2"))) inline void transpose3(__m256d x, __m256d y, __m256d z, __m256d out[4]) {
    const __m256d a = _mm256_unpacklo_pd(x, y), b = _mm256_unpackhi_pd(x, y);  // x0 y0 x2 y2, x1 y1 x3 y3
    const __m256d c = _mm256_unpacklo_pd(z, z), d = _mm256_unpackhi_pd(z, z);  // z0 z0 z2 z2, z1 z1 z3 z3
    out[0] = _mm256_permute2f128_pd(a, c, 0x20);
    out[1] = _mm256_permute2f128_pd(b, d, 0x20);
    out[2] = _mm256_permute2f128_pd(a, c, 0x31);
    out[3] = _mm256_permute2f128_pd(b, d, 0x31);
}

// Four contacts at a time: the batch's fields loaded four lanes at once and transposed to one
// (x, y, z) register per contact; a sum's fourth lane (the next particle's x) is stored back
// as it was loaded, and a share's two stores overlap (the second one's fourth lane is where
// j goes, written after it).
__attribute__((target("avx2"))) void sumPairResultsAvx2(const PairBatch& batch, const std::int32_t* kk,
                                                        std::int64_t n, PairSums& s) {
    using F = PairBatch::Field;
    const double* d = batch.data.data();
    const std::int64_t cap = batch.cap;
    __m256d tally[4];
    for (int a = 0; a < 4; ++a) tally[a] = _mm256_loadu_pd(s.tally[a]);
    std::int64_t c = 0;
    for (; c + 4 <= n; c += 4) {
        const double* dc = d + c;
        const auto load = [dc, cap](F f) __attribute__((target("avx2"))) { return _mm256_loadu_pd(dc + f * cap); };
        __m256d force[4], ti[4], tj[4], shear[4];
        transpose3(load(F::Fx), load(F::Fy), load(F::Fz), force);
        transpose3(load(F::Tix), load(F::Tiy), load(F::Tiz), ti);
        transpose3(load(F::Tjx), load(F::Tjy), load(F::Tjz), tj);
        transpose3(load(F::Sx), load(F::Sy), load(F::Sz), shear);
        tally[0] = _mm256_add_pd(tally[0], load(F::SlideWork));
        tally[1] = _mm256_add_pd(tally[1], load(F::SpringCap));
        tally[2] = _mm256_add_pd(tally[2], load(F::RollLoss));
        tally[3] = _mm256_add_pd(tally[3], load(F::Damp));
        for (int q = 0; q < 4; ++q) {
            const std::int32_t k = kk[c + q];
            const std::int64_t li = s.i[k] - s.base;
            double* f = s.f + 3 * li;
            double* t = s.t + 3 * li;
            const __m256d f0 = _mm256_loadu_pd(f), t0 = _mm256_loadu_pd(t);
            _mm256_storeu_pd(f, _mm256_blend_pd(_mm256_add_pd(f0, force[q]), f0, 0x8));
            _mm256_storeu_pd(t, _mm256_blend_pd(_mm256_sub_pd(t0, ti[q]), t0, 0x8));
            PairShare* sh = s.shares + s.linkEnd[s.link[k]]++;
            _mm256_storeu_pd(sh->f.data(), force[q]);
            _mm256_storeu_pd(sh->tj.data(), tj[q]);
            sh->j = s.j[k] & s.jMask;
            double* h = s.shear + 3 * k;
            _mm_storeu_pd(h, _mm256_castpd256_pd128(shear[q]));
            _mm_storel_pd(h + 2, _mm256_extractf128_pd(shear[q], 1));
        }
    }
    for (int a = 0; a < 4; ++a) _mm256_storeu_pd(s.tally[a], tally[a]);
    for (; c < n; ++c) sumOne(batch, kk, c, s);
}
#endif

}  // namespace

void sumPairResults(const PairBatch& batch, const std::int32_t* k, std::int64_t n, PairSums& s, bool simd) {
    static_assert(offsetof(PairShare, tj) == 3 * sizeof(double) && offsetof(PairShare, j) == 6 * sizeof(double) &&
                      sizeof(PairShare) >= 7 * sizeof(double),
                  "a share's second 4-double store ends inside the share");
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (simd && avx2) {
        sumPairResultsAvx2(batch, k, n, s);
        return;
    }
#endif
    (void)simd;
    for (std::int64_t c = 0; c < n; ++c) sumOne(batch, k, c, s);
}

namespace {

template <bool Rolling>
void stageOne(const PairSource& src, std::int64_t c, double* st, std::int64_t cap) {
    const PairIn g = gatherPair<Rolling>(src, c);
    for (int f = 0; f < PairIn::kFields; ++f) st[f * cap + c] = g.v[f];
}

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx2"))) inline void put(double* st, std::int64_t cap, int f, std::int64_t c, __m256d v) {
    _mm256_storeu_pd(st + f * cap + c, v);
}
// Fields first, first + 1, first + 2 = a[k] - b[k] for k < 3 (an x, y, z difference).
static_assert(PairIn::Dy == PairIn::Dx + 1 && PairIn::Dz == PairIn::Dx + 2 && PairIn::Dvy == PairIn::Dvx + 1 &&
              PairIn::Dvz == PairIn::Dvx + 2);
__attribute__((target("avx2"))) inline void putDifference(double* st, std::int64_t cap, int first, std::int64_t c,
                                                          const __m256d* a, const __m256d* b) {
    for (int k = 0; k < 3; ++k) put(st, cap, first + k, c, _mm256_sub_pd(a[k], b[k]));
}

template <bool Rolling>
__attribute__((target("avx2"))) void stagePairsAvx2(const PairSource& src, std::int64_t n, double* st,
                                                    std::int64_t cap) {
    std::int64_t c = 0;
    for (; c + 4 <= n; c += 4) {
        std::int32_t k[4], i[4], j[4];
        for (int l = 0; l < 4; ++l) {
            k[l] = src.k[c + l];
            i[l] = src.i[k[l]];
            j[l] = src.j[k[l]];
        }
        __m256d pi[4], pj[4];
        transpose4(src.posr, 4, 0, i, pi);
        transpose4(src.posr, 4, 0, j, pj);
        putDifference(st, cap, PairIn::Dx, c, pi, pj);
        put(st, cap, PairIn::Ri, c, pi[3]);
        put(st, cap, PairIn::Rj, c, pj[3]);
        __m256d vi[4], vj[4], wi[4], wj[4];  // (vx, vy, vz, wx), then (wy, wz, -, -)
        transpose4(src.motion, 8, 0, i, vi);
        transpose4(src.motion, 8, 0, j, vj);
        transpose4(src.motion, 8, 4, i, wi);
        transpose4(src.motion, 8, 4, j, wj);
        putDifference(st, cap, PairIn::Dvx, c, vi, vj);
        put(st, cap, PairIn::Wix, c, vi[3]);
        put(st, cap, PairIn::Wiy, c, wi[0]);
        put(st, cap, PairIn::Wiz, c, wi[1]);
        put(st, cap, PairIn::Wjx, c, vj[3]);
        put(st, cap, PairIn::Wjy, c, wj[0]);
        put(st, cap, PairIn::Wjz, c, wj[1]);
        // (m*, R*) per slot, 16 bytes: slots 0 and 2 in one register, 1 and 3 in the other.
        const double* pc = src.pairConst;
        const __m256d t0 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pc + 2 * k[0])),
                                                _mm_loadu_pd(pc + 2 * k[2]), 1);
        const __m256d t1 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(pc + 2 * k[1])),
                                                _mm_loadu_pd(pc + 2 * k[3]), 1);
        put(st, cap, PairIn::Meff, c, _mm256_unpacklo_pd(t0, t1));
        put(st, cap, PairIn::Reff, c, _mm256_unpackhi_pd(t0, t1));
        for (int l = 0; l < 4; ++l) {
            for (int a = 0; a < 3; ++a) st[(PairIn::Sx + a) * cap + c + l] = src.shear[3 * k[l] + a];
            st[PairIn::InvI * cap + c + l] = Rolling ? src.invI[i[l]] + src.invI[j[l]] : 0.0;
        }
    }
    for (; c < n; ++c) stageOne<Rolling>(src, c, st, cap);
}
#endif

}  // namespace

void stagePairs(const PairSource& src, std::int64_t n, bool rolling, double* st, std::int64_t cap) {
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) {
        if (rolling)
            stagePairsAvx2<true>(src, n, st, cap);
        else
            stagePairsAvx2<false>(src, n, st, cap);
        return;
    }
#endif
    for (std::int64_t c = 0; c < n; ++c)
        if (rolling)
            stageOne<true>(src, c, st, cap);
        else
            stageOne<false>(src, c, st, cap);
}

namespace {

template <class Model>
[[gnu::always_inline]] inline void wallRange(const double* in, const double* mu, double* out, std::int64_t cap,
                                             std::int64_t n, const CompiledLaw& law, double dt) {
#pragma omp simd
    for (std::int64_t c = 0; c < n; ++c) {
        const ContactIn x{in[c],           in[cap + c],     in[2 * cap + c], in[3 * cap + c],
                          in[4 * cap + c], in[5 * cap + c], in[6 * cap + c], in[7 * cap + c],
                          in[8 * cap + c], in[9 * cap + c], in[10 * cap + c], in[11 * cap + c]};
        const double muC = mu[c] < 0.0 ? law.mu : mu[c];
        ContactOut o;
        contactLawOf<Model>(law, x, muC, dt, o);
        out[c] = o.fx;
        out[cap + c] = o.fy;
        out[2 * cap + c] = o.fz;
        out[3 * cap + c] = o.tx;
        out[4 * cap + c] = o.ty;
        out[5 * cap + c] = o.tz;
        out[6 * cap + c] = o.sx;
        out[7 * cap + c] = o.sy;
        out[8 * cap + c] = o.sz;
        out[9 * cap + c] = o.slideWork;
        out[10 * cap + c] = o.springCap;
        out[11 * cap + c] = o.damp;
    }
}

template <class N, class... T>
[[gnu::always_inline]] inline bool wallNormal(contact::ModelList<T...>, const double* in, const double* mu,
                                              double* out, std::int64_t cap, std::int64_t n, const CompiledLaw& law,
                                              double dt) {
    if (static_cast<std::uint8_t>(N::kId) != law.normal) return false;
    return ((static_cast<std::uint8_t>(T::kId) == law.tangential
                 ? (wallRange<contact::Composed<N, T>>(in, mu, out, cap, n, law, dt), true)
                 : false) ||
            ...);
}
template <class... N>
[[gnu::always_inline]] inline void wallComposed(contact::ModelList<N...>, const double* in, const double* mu,
                                                double* out, std::int64_t cap, std::int64_t n, const CompiledLaw& law,
                                                double dt) {
    (wallNormal<N>(contact::TangentialModels{}, in, mu, out, cap, n, law, dt) || ...);
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void wallKernel(const double* in, const double* mu, double* out, std::int64_t cap, std::int64_t n,
                const CompiledLaw& law, double dt) {
    const CompiledLaw l = law;
    wallComposed(contact::NormalModels{}, in, mu, out, cap, n, l, dt);
}

void WallBatch::runLaws(const CompiledLaw* laws, double dt) {
    if (m_n == 0) return;
    bool one = true;
    for (std::int64_t c = 1; c < m_n; ++c) one &= m_law[c] == m_law[0];
    if (one) {
        wallKernel(m_in.data(), m_mu.data(), m_out.data(), m_cap, m_n, laws[m_law[0]], dt);
        return;
    }
    // Laws differ (terrain surfaces with their own law): each law's contacts through the kernel
    // together, gathered in ascending order and their results put back in place. The kernel
    // computes each lane as the one-contact law does, so the bits are those of a uniform batch.
    m_group.resize(static_cast<std::size_t>(m_n));
    m_gIn.resize(static_cast<std::size_t>(m_n * kIn));
    m_gOut.resize(static_cast<std::size_t>(m_n * kOut));
    m_gMu.resize(static_cast<std::size_t>(m_n));
    m_done.assign(static_cast<std::size_t>(m_n), 0);
    for (std::int64_t c0 = 0; c0 < m_n; ++c0) {
        if (m_done[c0]) continue;
        const std::int32_t law = m_law[c0];
        std::int64_t k = 0;
        for (std::int64_t c = c0; c < m_n; ++c)
            if (m_law[c] == law) {
                m_group[k++] = c;
                m_done[c] = 1;
            }
        for (int f = 0; f < kIn; ++f)
            for (std::int64_t j = 0; j < k; ++j) m_gIn[f * m_n + j] = m_in[f * m_cap + m_group[j]];
        for (std::int64_t j = 0; j < k; ++j) m_gMu[j] = m_mu[m_group[j]];
        wallKernel(m_gIn.data(), m_gMu.data(), m_gOut.data(), m_n, k, laws[law], dt);
        for (int f = 0; f < kOut; ++f)
            for (std::int64_t j = 0; j < k; ++j) m_out[f * m_cap + m_group[j]] = m_gOut[f * m_n + j];
    }
}

}  // namespace rockslide::dem::detail
