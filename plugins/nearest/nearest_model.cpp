// Prediction and input derivatives of NearestModel (see nearest_model.hpp
// for the formulas); the neighbours come from NeighbourIndex.
#include "nearest_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ebnn/error.hpp"

namespace ebnn::nearest {
namespace {

/// Per-thread work space: const methods stay thread-safe and allocate only
/// the first time a thread meets a larger problem.
struct Scratch {
    Neighbours near;
    std::vector<double> weight, dist, dot;
    Vector diff, value, stv;

    void fit(Index k, Index d, Index m) {
        if (weight.size() < static_cast<std::size_t>(k)) {
            weight.resize(static_cast<std::size_t>(k));
            dist.resize(weight.size());
            dot.resize(weight.size());
        }
        if (diff.size() != d) diff.resize(d), stv.resize(d);
        if (value.size() != m) value.resize(m);
    }
};

thread_local Scratch scratch;

}  // namespace

NearestModel::NearestModel(Index input_dim, Index output_dim, Options options)
    : d_(input_dim), m_(output_dim), opt_(std::move(options)) {
    if (d_ <= 0 || m_ <= 0) throw DimensionError("nearest: input and output sizes must be positive");
    if (opt_.input_scale.size() == 0) opt_.input_scale = Vector::Ones(d_);
    if (opt_.input_scale.size() != d_)
        throw DimensionError("nearest: input_scale has " + std::to_string(opt_.input_scale.size()) +
                             " entries for " + std::to_string(d_) + " inputs");
    inv_scale2_ = opt_.input_scale.array().square().inverse().matrix();
    X_.resize(d_, 0);
    Y_.resize(m_, 0);
    index_ = std::make_unique<NeighbourIndex>(inv_scale2_);
    index_->assign(X_, 0);
    cache_ = std::make_unique<NeighbourCache>(d_, opt_.neighbors);
}

void NearestModel::evaluate(ConstVectorRef x, VectorRef y, const double* v, double* out) const {
    evaluate_memory(x, y, v, out);
    if (opt_.prior_radius > 0.0) blend_prior(x, y, v, out);
}

// f = b f_mem + (1 - b) v0 with b = exp(-d_1^2 / r^2), d_1 the scaled
// distance to the nearest stored point (which evaluate_memory left in the
// scratch); J^T v = b J_mem^T v + (v . (f_mem - v0)) grad b,
// grad b = -2 b / r^2 (x - x_1) / scale^2.
void NearestModel::blend_prior(ConstVectorRef x, VectorRef y, const double* v, double* out) const {
    const double v0 = opt_.prior_value;
    if (X_.cols() == 0) {
        y.setConstant(v0);
        return;  // the gradient stays 0
    }
    const Neighbours& near = scratch.near;
    const double r2 = opt_.prior_radius * opt_.prior_radius;
    const double b = std::exp(-near.dist2(0) / r2);
    if (out) {
        Eigen::Map<Vector> grad(out, d_);
        const Eigen::Map<const Vector> vv(v, m_);
        const double c = vv.dot(y) - v0 * vv.sum();  // v . (f_mem - v0)
        grad *= b;
        grad += (c * -2.0 * b / r2) * ((x - X_.col(near.index(0))).array() * inv_scale2_.array()).matrix();
    }
    y = b * y + Vector::Constant(m_, (1.0 - b) * v0);
}

void NearestModel::evaluate_memory(ConstVectorRef x, VectorRef y, const double* v, double* out) const {
    y.setZero();
    Eigen::Map<Vector> grad(out, out ? d_ : 0);
    if (out) grad.setZero();
    const Index n = X_.cols();
    if (n == 0) return;
    const Index K = std::min(opt_.neighbors, n);
    Scratch& s = scratch;
    s.fit(K, d_, m_);

    cache_->search(x, K, *index_, s.near);  // sorted; ties: the earlier stored point first

    const bool weighted = opt_.weighting == Weighting::inverse_distance && K > 1;
    double U = 0.0;
    for (Index k = 0; k < K; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        if (weighted) {
            s.dist[kk] = std::sqrt(s.near.dist2(k));
            const double base = s.dist[kk] + opt_.distance_epsilon;
            s.weight[kk] = opt_.distance_power == 1.0 ? 1.0 / base : std::pow(base, -opt_.distance_power);
        } else {
            s.weight[kk] = 1.0;
        }
        U += s.weight[kk];
    }
    for (Index k = 0; k < K; ++k) s.weight[static_cast<std::size_t>(k)] /= U;

    const bool slopes = S_.size() > 0;
    const Eigen::Map<const Vector> vv(v, v ? m_ : 0);
    for (Index k = 0; k < K; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const Index i = s.near.index(k);
        const double w = s.weight[kk];
        s.value = Y_.col(i);  // g_k = y_k + S_k (x - x_k)
        if (slopes) {
            const Eigen::Map<const Matrix> Sk(S_.col(i).data(), m_, d_);
            s.diff.noalias() = x - X_.col(i);
            s.value.noalias() += Sk * s.diff;
            if (out) {
                s.stv.noalias() = Sk.transpose() * vv;
                grad += w * s.stv;
            }
        }
        y += w * s.value;
        if (out) s.dot[kk] = vv.dot(s.value);
    }
    if (!out || !weighted) return;

    // Weight derivatives: sum_k (c_k - c_bar) / U * grad u_k, c = v . g.
    // (U here is the unnormalised sum, u_k = w_k U.)
    const double c_bar = vv.dot(y);
    const double p = opt_.distance_power;
    for (Index k = 0; k < K; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const double dk = s.dist[kk];
        if (dk == 0.0) continue;  // the cone's tip: no derivative, take 0
        const double base = dk + opt_.distance_epsilon;
        const double u = s.weight[kk] * U;
        // grad u_k = -p u_k / base * (x - x_k) / (scale^2 d_k)
        const double coef = (s.dot[kk] - c_bar) / U * (-p * u / (base * dk));
        grad += coef * ((x - X_.col(s.near.index(k))).array() * inv_scale2_.array()).matrix();
    }
}

void NearestModel::predict_batch(ConstMatrixRef X, MatrixRef Y) const {
    if (X.rows() != d_ || Y.rows() != m_ || Y.cols() != X.cols())
        throw DimensionError("nearest: predict_batch expects " + std::to_string(d_) + " x n inputs and " +
                             std::to_string(m_) + " x n outputs");
    for (Index c = 0; c < X.cols(); ++c) evaluate(X.col(c), Y.col(c), nullptr, nullptr);
}

void NearestModel::predict_one(ConstVectorRef x, VectorRef y) const {
    check_input(x);
    if (y.size() != m_) throw DimensionError("nearest: predict_one expects an output of size " + std::to_string(m_));
    evaluate(x, y, nullptr, nullptr);
}

void NearestModel::check_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const {
    check_input(x);
    if (v.size() != m_ || out.size() != d_)
        throw DimensionError("nearest: vjp expects a cotangent of size " + std::to_string(m_) +
                             " and an output of size " + std::to_string(d_));
}

void NearestModel::vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const {
    check_vjp(x, v, out);
    thread_local Vector y;
    if (y.size() != m_) y.resize(m_);
    evaluate(x, y, v.data(), out.data());
}

void NearestModel::predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const {
    check_vjp(x, v, out);
    evaluate(x, y, v.data(), out.data());
}

}  // namespace ebnn::nearest
