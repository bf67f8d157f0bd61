// The fused kick and drift of free particles (detail/KickDrift.hpp): one particle per
// iteration, its x, y, z in three lanes of an AVX2 register (the fourth lane carries the
// neighbouring double of each record and is stored back as it was loaded).
#include "dem/detail/KickDrift.hpp"

#include <algorithm>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace rockslide::dem::detail {

#if defined(__x86_64__) && defined(__GNUC__)
namespace {

__attribute__((target("avx2"))) std::int64_t kickDriftAvx2(const KickArrays& a, std::int64_t i0, std::int64_t i1,
                                                           double dt, DriftBounds& b) {
    const __m256d halfDt = _mm256_set1_pd(0.5 * dt), vdt = _mm256_set1_pd(dt);
    __m256d lo = _mm256_setr_pd(b.lo[0], b.lo[1], b.lo[2], 0.0), hi = _mm256_setr_pd(b.hi[0], b.hi[1], b.hi[2], 0.0);
    double max2 = b.max2;
    std::int64_t i = i0;
    for (; i < i1 && a.flags[i] == 0; ++i) {
        double* mo = a.motion + 8 * i;
        double* pr = a.posr + 4 * i;
        const __m256d hm = _mm256_mul_pd(halfDt, _mm256_set1_pd(a.invM[i]));  // (0.5 dt) / m
        const __m256d hI = _mm256_mul_pd(halfDt, _mm256_set1_pd(a.invI[i]));
        const __m256d hf = _mm256_mul_pd(hm, _mm256_loadu_pd(a.f[i].data()));
        const __m256d ht = _mm256_mul_pd(hI, _mm256_loadu_pd(a.t[i].data()));
        const __m256d v0 = _mm256_loadu_pd(mo), w0 = _mm256_loadu_pd(mo + 3);  // (vx vy vz wx), (wx wy wz pad)
        const __m256d v = _mm256_add_pd(_mm256_add_pd(v0, hf), hf);
        const __m256d w = _mm256_add_pd(_mm256_add_pd(w0, ht), ht);
        const __m256d x0 = _mm256_loadu_pd(pr);
        const __m256d x = _mm256_blend_pd(_mm256_add_pd(x0, _mm256_mul_pd(vdt, v)), x0, 0x8);  // r as it was
        _mm256_storeu_pd(mo, _mm256_blend_pd(v, v0, 0x8));      // wx as it was: the next store writes it
        _mm256_storeu_pd(mo + 3, _mm256_blend_pd(w, w0, 0x8));  // the padding as it was
        _mm256_storeu_pd(pr, x);
        const __m256d d = _mm256_sub_pd(x, _mm256_loadu_pd(a.xRef[i].data()));
        alignas(32) double dd[4];
        _mm256_store_pd(dd, d);
        max2 = std::max(max2, Vec3(dd[0], dd[1], dd[2]).squaredNorm());  // the scalar form's sum
        lo = _mm256_min_pd(d, lo);  // std::min(lo, d): d where d < lo
        hi = _mm256_max_pd(d, hi);
    }
    alignas(32) double l[4], h[4];
    _mm256_store_pd(l, lo);
    _mm256_store_pd(h, hi);
    for (int k = 0; k < 3; ++k) b.lo[k] = l[k], b.hi[k] = h[k];
    b.max2 = max2;
    return i;
}

}  // namespace
#endif

std::int64_t kickDriftFree(const KickArrays& a, std::int64_t i0, std::int64_t i1, double dt, DriftBounds& b) {
#if defined(__x86_64__) && defined(__GNUC__)
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) return kickDriftAvx2(a, i0, i1, dt, b);
#endif
    (void)a, (void)i1, (void)dt, (void)b;
    return i0;
}

}  // namespace rockslide::dem::detail
