#pragma once
// Shared helpers of the mlp tests: creating the plugin through the registry
// and small seeded data sets.
#include <cmath>
#include <memory>

#include <nlohmann/json.hpp>

#include "batch_passes.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/training_set.hpp"

namespace mlp_test {

using ebnn::Index;
using ebnn::Matrix;
using ebnn::Vector;

inline ebnn::PluginRegistry& registry() {
    static ebnn::PluginRegistry r;  // finds the build tree's plugins folder itself
    return r;
}

inline ebnn::ApproximatorSpec spec(Index in, Index out, nlohmann::json params, std::uint64_t seed = 7) {
    ebnn::ApproximatorSpec s;
    s.input_dim = in;
    s.output_dim = out;
    s.params = std::move(params);
    s.seed = seed;
    return s;
}

inline std::shared_ptr<ebnn::Approximator> make(Index in, Index out, nlohmann::json params,
                                                std::uint64_t seed = 7) {
    return registry().create_approximator("mlp", spec(in, out, std::move(params), seed));
}

/// n examples with inputs far from standard (mean ~3, spread ~2) and outputs
/// of another scale, so a fit makes the input/output scaling non-trivial.
inline ebnn::TrainingSet offset_data(Index in, Index out, Index n, std::uint64_t seed) {
    ebnn::Rng rng(seed);
    ebnn::TrainingSet d;
    d.inputs.resize(in, n);
    d.targets.resize(out, n);
    for (Index j = 0; j < n; ++j) {
        for (Index i = 0; i < in; ++i) d.inputs(i, j) = 3.0 + 2.0 * (i + 1) * rng.uniform(-1.0, 1.0);
        for (Index k = 0; k < out; ++k)
            d.targets(k, j) = 0.5 + 0.4 * std::sin(d.inputs.col(j).sum() + static_cast<double>(k));
    }
    return d;
}

/// Bounds on the batched passes' error (vjp_batch, jacobian_batch) against the
/// per-example ones, in ulps of a column's largest entry: the baseline copy
/// sums in another order (measured: at most 6.7), the AVX2 one also fuses
/// multiply-adds (at most 158, a 4-8-1 tanh net's vjp_batch). A wrong entry
/// is off by some 10^15.
inline constexpr double kBaselineUlps = 32, kAvx2Ulps = 512;

/// The bound for the copy this CPU runs.
inline double batched_bound_ulps() { return ebnn::mlp::batch::avx2::available() ? kAvx2Ulps : kBaselineUlps; }

/// A seeded random vector in [lo, hi).
inline Vector random_vector(ebnn::Rng& rng, Index n, double lo, double hi) {
    Vector v(n);
    for (Index i = 0; i < n; ++i) v[i] = rng.uniform(lo, hi);
    return v;
}

}  // namespace mlp_test
