// sigmoid_in_place (see sigmoid.hpp).
#include "sigmoid.hpp"

#include <Eigen/Core>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__) && !defined(__AVX__) && !defined(__FMA__)
#include <immintrin.h>
#define EBNN_MLP_SIGMOID_AVX2 1  // only where Eigen's own vectors are SSE2's
#endif

namespace ebnn::mlp::detail {

void sigmoid_eigen(double* z, std::size_t n) {
    Eigen::Map<Eigen::ArrayXd> a(z, static_cast<Eigen::Index>(n));
    a = 1.0 / (1.0 + (-a).exp());
}

#ifdef EBNN_MLP_SIGMOID_AVX2
namespace {

// Eigen's pexp_double (Eigen/src/Core/arch/Default/GenericPacketMathFunctions.h)
// and pldexp<Packet2d>, lane for lane: Eigen's pmin(a, b) is min_pd(b, a)
// and pmax(a, b) max_pd(b, a) (std::min's NaN rule), pmadd(a, b, c) is
// a * b + c in two roundings (no FMA on the baseline).
/// v in every lane.
__attribute__((target("avx2"))) __m256d splat(double v) { return _mm256_set1_pd(v); }

/// 2^k per lane, for integers k with k + 1023 in [1, 2046].
__attribute__((target("avx2"))) __m256d pow2(__m128i k) {
    return _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm_add_epi32(k, _mm_set1_epi32(1023))), 52));
}

__attribute__((target("avx2"))) __m256d exp4(__m256d x0) {
    __m256d x = _mm256_max_pd(splat(-709.784), _mm256_min_pd(splat(709.784), x0));
    __m256d fx = _mm256_floor_pd(_mm256_add_pd(_mm256_mul_pd(splat(1.4426950408889634073599), x), splat(0.5)));
    x = _mm256_sub_pd(x, _mm256_mul_pd(fx, splat(0.693145751953125)));
    x = _mm256_sub_pd(x, _mm256_mul_pd(fx, splat(1.42860682030941723212e-6)));
    const __m256d x2 = _mm256_mul_pd(x, x);
    __m256d px = splat(1.26177193074810590878e-4);
    px = _mm256_add_pd(_mm256_mul_pd(px, x2), splat(3.02994407707441961300e-2));
    px = _mm256_add_pd(_mm256_mul_pd(px, x2), splat(9.99999999999999999910e-1));
    px = _mm256_mul_pd(px, x);
    __m256d qx = splat(3.00198505138664455042e-6);
    qx = _mm256_add_pd(_mm256_mul_pd(qx, x2), splat(2.52448340349684104192e-3));
    qx = _mm256_add_pd(_mm256_mul_pd(qx, x2), splat(2.27265548208155028766e-1));
    qx = _mm256_add_pd(_mm256_mul_pd(qx, x2), splat(2.00000000000000000009e0));
    x = _mm256_div_pd(px, _mm256_sub_pd(qx, px));
    x = _mm256_add_pd(_mm256_mul_pd(splat(2.0), x), splat(1.0));
    // pldexp(x, fx): 2^fx as (2^b)^3 2^(e - 3b), b = floor(e / 4), each
    // factor a normal double, so that no product underflows early.
    const __m128i e = _mm256_cvtpd_epi32(_mm256_min_pd(splat(2099.0), _mm256_max_pd(splat(-2099.0), fx)));
    const __m128i b = _mm_srai_epi32(e, 2);
    const __m128i r = _mm_sub_epi32(_mm_sub_epi32(_mm_sub_epi32(e, b), b), b);
    const __m256d cb = pow2(b);
    __m256d out = _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(x, cb), cb), cb);
    out = _mm256_mul_pd(out, pow2(r));
    return _mm256_max_pd(x0, out);
}

// Eigen's packet expression: 1 / (1 + pexp(pnegate(z))), pnegate flipping the sign bit.
__attribute__((target("avx2"))) __m256d sigmoid4(__m256d z) {
    const __m256d e = exp4(_mm256_xor_pd(z, splat(-0.0)));
    return _mm256_div_pd(splat(1.0), _mm256_add_pd(splat(1.0), e));
}

}  // namespace

__attribute__((target("avx2"))) void sigmoid_avx2(double* z, std::size_t n) {
    // Eigen's split: scalars up to the first 16-byte boundary, pairs, an odd last scalar.
    const auto address = reinterpret_cast<std::uintptr_t>(z);
    std::size_t head = address % alignof(double) != 0 ? n : (address / sizeof(double)) % 2;
    if (head > n) head = n;
    const std::size_t end = head + (n - head) / 2 * 2;
    for (std::size_t i = 0; i < head; ++i) z[i] = 1.0 / (1.0 + std::exp(-z[i]));
    std::size_t i = head;
    for (; i + 4 <= end; i += 4) _mm256_storeu_pd(z + i, sigmoid4(_mm256_loadu_pd(z + i)));
    if (i < end) {  // one pair left
        const __m128d pair = _mm_loadu_pd(z + i);
        _mm_storeu_pd(z + i, _mm256_castpd256_pd128(sigmoid4(_mm256_set_m128d(pair, pair))));
    }
    for (i = end; i < n; ++i) z[i] = 1.0 / (1.0 + std::exp(-z[i]));
}

bool avx2_available() {
    static const bool yes = [] {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") != 0;
    }();
    return yes;
}
#else
void sigmoid_avx2(double* z, std::size_t n) { sigmoid_eigen(z, n); }
bool avx2_available() { return false; }
#endif

}  // namespace ebnn::mlp::detail

namespace ebnn::mlp {

void sigmoid_in_place(double* z, std::size_t n) {
    if (detail::avx2_available())
        detail::sigmoid_avx2(z, n);
    else
        detail::sigmoid_eigen(z, n);
}

}  // namespace ebnn::mlp
