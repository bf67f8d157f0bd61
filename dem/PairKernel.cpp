// The pair contact kernel over a batch of touching pairs, one SIMD lane per contact. Built
// for AVX-512, AVX2 and plain x86-64, the best one picked at load time (function
// multiversioning). Without fused multiply-add (-ffp-contract=off on this library) every
// version does the same IEEE operations per contact, so all of them give the same bits.
#include "dem/detail/ContactKernel.hpp"
#include "dem/detail/SimulationImpl.hpp"

namespace rockslide::dem::detail {
namespace {

template <bool Hertz>
[[gnu::always_inline]] inline void runBatch(PairBatch& batch, std::int64_t n, const CompiledLaw* laws, std::int32_t uniformLaw, double dt) {
    double* d = batch.data.data();
    const std::int64_t cap = batch.cap;
    if (uniformLaw >= 0) {
        const CompiledLaw law = laws[uniformLaw];
#pragma omp simd
        for (std::int64_t c = 0; c < n; ++c) pairContact<Hertz>(d, cap, c, law, dt);
    } else {
        const std::int32_t* lawOf = batch.law.data();
#pragma omp simd
        for (std::int64_t c = 0; c < n; ++c) pairContact<Hertz>(d, cap, c, laws[lawOf[c]], dt);
    }
}

}  // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void pairKernel(PairBatch& batch, std::int64_t n, const CompiledLaw* laws, std::int32_t uniformLaw, bool hertz,
                double dt) {
    if (hertz)
        runBatch<true>(batch, n, laws, uniformLaw, dt);
    else
        runBatch<false>(batch, n, laws, uniformLaw, dt);
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx512f", "avx2", "default")))
#endif
void touchingPairs(const double* posr, const std::int32_t* pairI, const std::int32_t* pairJ, std::uint8_t* touch,
                   std::int64_t k0, std::int64_t k1, std::uint8_t* code) {
#pragma omp simd
    for (std::int64_t k = k0; k < k1; ++k) {
        const double* pi = posr + 4 * static_cast<std::int64_t>(pairI[k]);
        const double* pj = posr + 4 * static_cast<std::int64_t>(pairJ[k]);
        const double dx = pi[0] - pj[0], dy = pi[1] - pj[1], dz = pi[2] - pj[2];
        const double rs = pi[3] + pj[3];
        const std::uint8_t now = dx * dx + dy * dy + dz * dz < rs * rs;
        const std::uint8_t was = touch[k];
        touch[k] = now;
        code[k - k0] = static_cast<std::uint8_t>(now | ((was & (now ^ 1)) << 1));
    }
}

}  // namespace rockslide::dem::detail
