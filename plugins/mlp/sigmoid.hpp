#pragma once
// The logistic sigmoid of a contiguous array, in place: what the hidden
// layers spend most of their time on (73 % of a 4-input net's forward pass).
//
// The x86-64 baseline the plugin is built for has 2 doubles per vector
// (SSE2). On a CPU with AVX2 the same arithmetic runs 4 at a time: Eigen
// 3.4's exp (pexp_double, after Cephes), step for step without fused
// multiply-adds, on the same elements, so the results are bit for bit those
// of the Eigen expression 1 / (1 + exp(-z)) the plugin used before. The
// elements Eigen leaves to std::exp (before the first 16-byte boundary and
// an odd last one) go there as before.
#include <cstddef>

namespace ebnn::mlp {

/// z[i] <- 1 / (1 + exp(-z[i])) for i < n.
void sigmoid_in_place(double* z, std::size_t n);

namespace detail {
/// The two ways of sigmoid_in_place, for the test that they agree: Eigen's
/// expression, and the AVX2 one (only where avx2_available()).
void sigmoid_eigen(double* z, std::size_t n);
void sigmoid_avx2(double* z, std::size_t n);
bool avx2_available();
}  // namespace detail

}  // namespace ebnn::mlp
