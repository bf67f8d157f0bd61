// The pair contact kernel over a batch of touching pairs, one SIMD lane per contact. Built
// for AVX-512, AVX2 and plain x86-64, the best one picked at load time (function
// multiversioning). Without fused multiply-add (-ffp-contract=off on this library) every
// version does the same IEEE operations per contact, so all of them give the same bits.
#include "dem/detail/ContactKernel.hpp"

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

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void touchingPairs(const double* posr, const std::int32_t* pairI, const std::int32_t* pairJ, std::uint8_t* touch,
                   std::int64_t k0, std::int64_t k1, std::uint8_t* code) {
#pragma omp simd
    for (std::int64_t k = k0; k < k1; ++k) {
        const std::int32_t i = pairI[k], j = pairJ[k];  // base[index] form: gathers
        const double dx = posr[4 * i] - posr[4 * j], dy = posr[4 * i + 1] - posr[4 * j + 1],
                     dz = posr[4 * i + 2] - posr[4 * j + 2];
        const double rs = posr[4 * i + 3] + posr[4 * j + 3];
        const std::uint8_t now = dx * dx + dy * dy + dz * dz < rs * rs;
        const std::uint8_t was = touch[k];
        touch[k] = now;
        code[k - k0] = static_cast<std::uint8_t>(now | ((was & (now ^ 1)) << 1));
    }
}

}  // namespace rockslide::dem::detail
