// The pair contact kernel over a batch of touching pairs, one SIMD lane per contact. Built
// for AVX-512, AVX2 and plain x86-64, the best one picked at load time (function
// multiversioning). Without fused multiply-add (-ffp-contract=off on this library) every
// version does the same IEEE operations per contact, so all of them give the same bits.
#include "dem/detail/ContactKernel.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <cstring>

namespace rockslide::dem::detail {
namespace {

template <bool Hertz, bool Rolling>
[[gnu::always_inline]] inline void runBatch(const PairSource& src, std::int64_t n,
                                            const CompiledLaw* laws, std::int32_t uniformLaw,
                                            double dt, PairBatch& batch) {
    double* out = batch.data.data();
    const std::int64_t cap = batch.cap;
    if (uniformLaw >= 0) {
        const CompiledLaw law = laws[uniformLaw];
#pragma omp simd
        for (std::int64_t c = 0; c < n; ++c) pairContact<Hertz, Rolling>(src, out, cap, c, law, dt);
    } else {
#pragma omp simd
        for (std::int64_t c = 0; c < n; ++c)
            pairContact<Hertz, Rolling>(src, out, cap, c, laws[src.law[src.k[c]]], dt);
    }
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void pairKernel(const PairSource& src, std::int64_t n, const CompiledLaw* laws, std::int32_t uniformLaw, bool hertz,
                bool rolling, double dt, PairBatch& batch) {
    batch.reserve(n);
    if (hertz && rolling)
        runBatch<true, true>(src, n, laws, uniformLaw, dt, batch);
    else if (hertz)
        runBatch<true, false>(src, n, laws, uniformLaw, dt, batch);
    else if (rolling)
        runBatch<false, true>(src, n, laws, uniformLaw, dt, batch);
    else
        runBatch<false, false>(src, n, laws, uniformLaw, dt, batch);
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
// Four entries at once: each particle's record (x, y, z, r) is one aligned 32-byte load, and
// four of them transposed give the four lanes' x, y, z and r (four loads and eight shuffles
// where a gather of the 16 doubles takes 16 loads and as many inserts). The arithmetic is
// the reference form's, operation for operation.
__attribute__((target("avx2"))) inline void lanes4(const double* posr, const std::int32_t* idx, __m256d& x,
                                                   __m256d& y, __m256d& z, __m256d& r) {
    const __m256d p0 = _mm256_load_pd(posr + 4 * static_cast<std::int64_t>(idx[0]));
    const __m256d p1 = _mm256_load_pd(posr + 4 * static_cast<std::int64_t>(idx[1]));
    const __m256d p2 = _mm256_load_pd(posr + 4 * static_cast<std::int64_t>(idx[2]));
    const __m256d p3 = _mm256_load_pd(posr + 4 * static_cast<std::int64_t>(idx[3]));
    const __m256d a = _mm256_unpacklo_pd(p0, p1);  // x0 x1 z0 z1
    const __m256d b = _mm256_unpackhi_pd(p0, p1);  // y0 y1 r0 r1
    const __m256d c = _mm256_unpacklo_pd(p2, p3);  // x2 x3 z2 z3
    const __m256d d = _mm256_unpackhi_pd(p2, p3);  // y2 y3 r2 r3
    x = _mm256_permute2f128_pd(a, c, 0x20);
    z = _mm256_permute2f128_pd(a, c, 0x31);
    y = _mm256_permute2f128_pd(b, d, 0x20);
    r = _mm256_permute2f128_pd(b, d, 0x31);
}

// Bit l of a 4-bit mask -> byte l (0 or 1) of a little-endian word.
constexpr std::uint32_t kSpread[16] = {0x00000000, 0x00000001, 0x00000100, 0x00000101, 0x00010000, 0x00010001,
                                       0x00010100, 0x00010101, 0x01000000, 0x01000001, 0x01000100, 0x01000101,
                                       0x01010000, 0x01010001, 0x01010100, 0x01010101};

__attribute__((target("avx2"))) void touchingPairsAvx2(const double* posr, const std::int32_t* pairI,
                                                       const std::int32_t* pairJ, std::uint8_t* touch,
                                                       std::int64_t k0, std::int64_t k1, std::uint8_t* code) {
    std::int64_t k = k0;
    for (; k + 4 <= k1; k += 4) {
        __m256d xi, yi, zi, ri, xj, yj, zj, rj;
        lanes4(posr, pairI + k, xi, yi, zi, ri);
        lanes4(posr, pairJ + k, xj, yj, zj, rj);
        const __m256d dx = _mm256_sub_pd(xi, xj), dy = _mm256_sub_pd(yi, yj), dz = _mm256_sub_pd(zi, zj);
        const __m256d rs = _mm256_add_pd(ri, rj);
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

}  // namespace rockslide::dem::detail
