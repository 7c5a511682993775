// The mlp's sigmoid: the AVX2 path gives the bits of Eigen's expression
// 1 / (1 + exp(-z)) (the plugin's results must not move with the CPU), on
// every split Eigen makes (a scalar before the first 16-byte boundary,
// pairs, an odd last scalar) and at the edges of exp (its clamp at
// +-709.784, results that underflow to subnormals, infinities, NaN).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <ios>
#include <limits>
#include <vector>

#include "activation.hpp"
#include "ebnn/random.hpp"
#include "sigmoid.hpp"

using namespace ebnn;

namespace {

std::vector<double> edge_values() {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> v = {0.0, -0.0, 1e-300, -1e-300, 4.9e-324, 0.5, -0.5, 36.7, -36.7, 37.5, 708.0, -708.0,
                             709.784, -709.784, 709.79, -709.79, 744.0, -744.0, 745.2, -745.2, 800.0, -800.0,
                             1e308, -1e308, inf, -inf, std::numeric_limits<double>::quiet_NaN()};
    for (double x = -750.0; x <= 750.0; x += 0.37) v.push_back(x);
    return v;
}

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

}  // namespace

TEST_CASE("mlp sigmoid: the AVX2 path gives Eigen's bits on every split and at exp's edges") {
    if (!mlp::detail::avx2_available()) {
        WARN("this CPU has no AVX2 (or the build is not SSE2-only): sigmoid_in_place is Eigen's expression");
        return;
    }
    Rng rng(5);
    std::vector<double> pool = edge_values();
    for (int i = 0; i < 20000; ++i) pool.push_back(4.0 * rng.normal());
    for (int i = 0; i < 2000; ++i) pool.push_back(rng.uniform(-760.0, 760.0));
    // Lengths 0..12 and 23..67 (step 11) at an aligned and an unaligned start, over the whole pool.
    std::vector<double> eigen(80), avx(80);
    std::size_t checked = 0;
    for (std::size_t start = 0; start + 68 < pool.size(); start += 61)
        for (std::size_t offset : {0u, 1u})
            for (std::size_t n = 0; n <= 67; n += (n < 12 ? 1 : 11)) {
                std::copy_n(pool.begin() + static_cast<std::ptrdiff_t>(start), n, eigen.begin() + static_cast<std::ptrdiff_t>(offset));
                std::copy_n(pool.begin() + static_cast<std::ptrdiff_t>(start), n, avx.begin() + static_cast<std::ptrdiff_t>(offset));
                mlp::detail::sigmoid_eigen(eigen.data() + offset, n);
                mlp::detail::sigmoid_avx2(avx.data() + offset, n);
                std::size_t i = 0;
                while (i < n && same_bits(eigen.data() + offset + i, avx.data() + offset + i, 1)) ++i;
                if (i < n) {
                    INFO(std::hexfloat << "offset " << offset << ", length " << n << ", element " << i << ": z = " << pool[start + i]
                                   << ", Eigen " << eigen[offset + i] << ", AVX2 " << avx[offset + i]);
                    REQUIRE(i == n);
                }
                checked += n;
            }
    CHECK(checked > 100000);
}

TEST_CASE("mlp sigmoid: activate gives Eigen's expression's bits on the storage the passes use") {
    Rng rng(9);
    Matrix M(15, 37);  // an odd height: Eigen's pairs cross columns
    for (Index i = 0; i < M.size(); ++i) M.data()[i] = 5.0 * rng.normal();
    const auto eigen_of = [](auto&& z) { z.array() = 1.0 / (1.0 + (-z.array()).exp()); };
    SECTION("a matrix and its leading columns") {
        Matrix a = M, b = M;
        mlp::activate(mlp::Activation::sigmoid, a);
        eigen_of(b);
        CHECK(same_bits(a.data(), b.data(), static_cast<std::size_t>(a.size())));
        a = M, b = M;
        auto la = a.leftCols(21);
        auto lb = b.leftCols(21);
        mlp::activate(mlp::Activation::sigmoid, la);
        eigen_of(lb);
        CHECK(same_bits(a.data(), b.data(), static_cast<std::size_t>(a.size())));
    }
    SECTION("maps at an unaligned start, and a block of rows (not one array)") {
        Matrix a = M, b = M;
        Eigen::Map<Matrix> ma(a.data() + 1, 15, 30), mb(b.data() + 1, 15, 30);
        mlp::activate(mlp::Activation::sigmoid, ma);
        eigen_of(mb);
        CHECK(same_bits(a.data(), b.data(), static_cast<std::size_t>(a.size())));
        Eigen::Map<Vector> va(a.data() + 3, 25), vb(b.data() + 3, 25);
        mlp::activate(mlp::Activation::sigmoid, va);
        eigen_of(vb);
        CHECK(same_bits(a.data(), b.data(), static_cast<std::size_t>(a.size())));
        auto ra = a.topRows(7);
        auto rb = b.topRows(7);
        mlp::activate(mlp::Activation::sigmoid, ra);
        eigen_of(rb);
        CHECK(same_bits(a.data(), b.data(), static_cast<std::size_t>(a.size())));
    }
}
