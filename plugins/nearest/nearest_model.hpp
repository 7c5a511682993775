#pragma once
// Memory-based approximator with first-order Taylor prediction (the "nearest
// neighbour generalization" Thrun 1995 used for Q in simulation):
//
//   f(x) = sum_{k in N(x)} w_k(x) (y_k + S_k (x - x_k))
//
// N(x): the K = min(neighbors, n) stored points nearest to x in the scaled
// metric d(x, x')^2 = sum_j ((x_j - x'_j) / scale_j)^2, ties broken towards
// the earlier stored point. Weights: equal (1/K), or u_k / sum u with
// u_k = (d_k + eps)^-p. Away from ties N(x) is locally constant, so the input
// Jacobian is exact:
//
//   J(x) = sum_k w_k S_k + sum_k g_k grad w_k^T,   g_k = y_k + S_k (x - x_k),
//   grad w_k = (grad u_k - w_k sum_j grad u_j) / U,
//   grad u_k = -p (d_k + eps)^(-p-1) (x - x_k) / (scale^2 d_k).
//
// With K = 1 (or equal weights) the second term vanishes: J = the stored
// slope, piecewise constant. An empty memory predicts 0 with zero slope.
// Optionally (Options::prior_radius > 0) predictions are blended towards a
// prior value away from the memory: optimistic initial values.
#include <memory>
#include <string>

#include "ebnn/approximator.hpp"
#include "neighbour_cache.hpp"
#include "neighbour_index.hpp"

namespace ebnn::nearest {

enum class Weighting { none, inverse_distance };
enum class SlopeUse { alpha_scaled, full };

struct Options {
    Index neighbors = 1;
    Weighting weighting = Weighting::inverse_distance;
    double distance_power = 1.0;
    double distance_epsilon = 1e-6;
    Vector input_scale;  ///< input_dim entries (all 1 when not given)
    SlopeUse slope_use = SlopeUse::alpha_scaled;
    bool report_loss = false;  ///< fit() then also reports its training losses (a pass over the memory)
    /// > 0: predictions far from the memory tend to prior_value (an
    /// optimistic initial value): f = b f_mem + (1 - b) prior_value,
    /// b = exp(-(d_1 / prior_radius)^2), d_1 the scaled distance to the
    /// nearest stored point; an empty memory predicts prior_value. 0: off.
    double prior_radius = 0.0;
    double prior_value = 0.0;  ///< in the units the model is fitted in (Q / q_scale for a Q function)
};

class NearestModel final : public Approximator {
public:
    NearestModel(Index input_dim, Index output_dim, Options options);

    Index input_dim() const override { return d_; }
    Index output_dim() const override { return m_; }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override;
    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override;
    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const override;
    void predict_one(ConstVectorRef x, VectorRef y) const override;

    bool supports_slopes() const override { return true; }
    /// Replaces the memory with `data`: inputs, targets and the slopes
    /// weighted as `slope_use` says.
    FitReport fit(const TrainingSet& data) override;
    void save(std::ostream& out) const override;
    void load(std::istream& in) override;

    Index memory_size() const { return X_.cols(); }

private:
    /// y = f(x); if v is given, out = J(x)^T v as well.
    void evaluate(ConstVectorRef x, VectorRef y, const double* v, double* out) const;
    /// evaluate() of the memory alone (the k-nearest Taylor blend).
    void evaluate_memory(ConstVectorRef x, VectorRef y, const double* v, double* out) const;
    /// Blends evaluate_memory()'s y (and J^T v in out) towards prior_value away from the memory.
    void blend_prior(ConstVectorRef x, VectorRef y, const double* v, double* out) const;
    void check_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const;
    /// Store a validated memory (the only mutation besides construction).
    void commit(Matrix X, Matrix Y, Matrix S);

    Index d_, m_;
    Options opt_;
    Vector inv_scale2_;  ///< 1 / scale_j^2
    Matrix X_;           ///< d x n stored inputs
    Matrix Y_;           ///< m x n stored values
    Matrix S_;           ///< (m d) x n stored slopes, column-major m x d each; empty = all zero
    std::unique_ptr<NeighbourIndex> index_;  ///< over the columns of X_
    std::unique_ptr<NeighbourCache> cache_;  ///< the neighbours of queries asked before (replay's)
};

}  // namespace ebnn::nearest
