#include "ebnn/rl/q_function.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn::rl {

namespace {

void check_models(const std::vector<std::shared_ptr<const DifferentiableModel>>& models) {
    if (models.empty()) throw DimensionError("Q needs one approximator per action, got none");
    for (std::size_t a = 0; a < models.size(); ++a) {
        if (!models[a]) throw Error("Q approximator " + std::to_string(a) + " is missing");
        if (models[a]->output_dim() != 1 || models[a]->input_dim() != models[0]->input_dim())
            throw DimensionError("Q approximator " + std::to_string(a) + " maps " +
                                 std::to_string(models[a]->input_dim()) + " -> " +
                                 std::to_string(models[a]->output_dim()) + ", expected " +
                                 std::to_string(models[0]->input_dim()) + " -> 1");
    }
}

}  // namespace

QFunction::QFunction(std::vector<std::shared_ptr<Approximator>> approximators, double value_scale,
                     std::string source)
    : trainable_(std::move(approximators)), source_(std::move(source)), value_scale_(value_scale) {
    if (!(value_scale > 0.0)) throw ConfigError("q_scale must be positive");
    models_.assign(trainable_.begin(), trainable_.end());
    check_models(models_);
    obs_dim_ = models_[0]->input_dim();
    fitted_.assign(models_.size(), false);
}

QFunction QFunction::fixed(std::vector<std::shared_ptr<const DifferentiableModel>> models, double value_scale) {
    check_models(models);
    QFunction q;
    q.models_ = std::move(models);
    q.obs_dim_ = q.models_[0]->input_dim();
    q.value_scale_ = value_scale;
    q.fitted_.assign(q.models_.size(), true);
    return q;
}

bool QFunction::supports_slopes() const {
    if (trainable_.empty()) return true;
    for (const auto& t : trainable_)
        if (!t->supports_slopes()) return false;
    return true;
}

std::shared_ptr<const Approximator> QFunction::approximator(int action) const {
    if (trainable_.empty()) return nullptr;
    return trainable_.at(static_cast<std::size_t>(action));
}

void QFunction::values(ConstMatrixRef S, MatrixRef Q) const {
    if (S.rows() != obs_dim_ || Q.rows() != action_count() || Q.cols() != S.cols())
        throw DimensionError("QFunction::values: shapes do not fit");
    thread_local Matrix buffer;  // scratch: grows, never shrinks, so calls do not allocate
    if (buffer.cols() < S.cols()) buffer.resize(1, S.cols());
    auto row = buffer.leftCols(S.cols());
    for (int a = 0; a < action_count(); ++a) {
        if (!fitted(a)) {
            Q.row(a).setZero();
            continue;
        }
        models_[static_cast<std::size_t>(a)]->predict_batch(S, row);
        // A NaN would pass the clamp below and reach the action choice (and
        // the TD targets) as a value no comparison can rank.
        if (!row.allFinite()) throw_not_finite(a, S, row);
        Q.row(a) = (value_scale_ * row).cwiseMax(lo_).cwiseMin(hi_);
    }
}

void QFunction::throw_not_finite(int action, ConstMatrixRef S, const Eigen::Ref<const Matrix>& row) const {
    Index j = 0;
    while (j + 1 < row.cols() && std::isfinite(row(0, j))) ++j;
    const Eigen::IOFormat flat(Eigen::StreamPrecision, Eigen::DontAlignCols, ", ", ", ", "", "", "[", "]");
    std::ostringstream state;
    state << S.col(j).transpose().format(flat);
    throw NumericalError(fmt::format("{} predicted Q = {} for action {} at the state {}", source_, row(0, j),
                                     action, state.str()));
}

void QFunction::set_bounds(double lo, double hi) {
    if (!(lo < hi)) throw ConfigError("Q bounds must satisfy lo < hi");
    lo_ = lo;
    hi_ = hi;
}

void QFunction::gradient(int action, ConstVectorRef s, VectorRef out) const {
    if (!fitted(action)) {
        out.setZero();
        return;
    }
    const auto& model = *models_[static_cast<std::size_t>(action)];
    if (std::isfinite(lo_) || std::isfinite(hi_)) {
        Eigen::Matrix<double, 1, 1> y;
        model.predict_one(s, y);
        const double v = value_scale_ * y[0];
        if (v < lo_ || v > hi_) {
            out.setZero();
            return;
        }
    }
    const Eigen::Matrix<double, 1, 1> one(value_scale_);
    model.vjp(s, one, out);
}

void QFunction::gradients(int action, ConstMatrixRef S, MatrixRef Out) const {
    if (S.rows() != obs_dim_ || Out.rows() != obs_dim_ || Out.cols() != S.cols())
        throw DimensionError("QFunction::gradients: shapes do not fit");
    if (!fitted(action)) {
        Out.setZero();
        return;
    }
    const auto& model = *models_[static_cast<std::size_t>(action)];
    if (!model.vjp_batch_exact()) {  // a matrix pass would round differently from gradient()
        for (Index i = 0; i < S.cols(); ++i) gradient(action, S.col(i), Out.col(i));
        return;
    }
    thread_local Matrix cotangents;  // scratch: grows, never shrinks
    if (cotangents.cols() < S.cols()) cotangents.resize(1, S.cols());
    auto V = cotangents.leftCols(S.cols());
    V.setConstant(value_scale_);
    model.vjp_batch(S, V, Out);
    if (std::isfinite(lo_) || std::isfinite(hi_)) {
        Eigen::Matrix<double, 1, 1> y;
        for (Index i = 0; i < S.cols(); ++i) {
            model.predict_one(S.col(i), y);
            const double v = value_scale_ * y[0];
            if (v < lo_ || v > hi_) Out.col(i).setZero();
        }
    }
}

FitReport QFunction::fit(int action, TrainingSet data) {
    if (trainable_.empty()) throw Error("this Q function is fixed; it cannot be fitted");
    // In place on the caller's (moved-in) set; dividing by 1 would change nothing.
    if (value_scale_ != 1.0) {
        data.targets /= value_scale_;
        if (data.has_slopes()) data.slopes /= value_scale_;
    }
    const auto report = trainable_[static_cast<std::size_t>(action)]->fit(data);
    fitted_[static_cast<std::size_t>(action)] = true;
    return report;
}

int greedy_action(const Matrix& q, Index col) {
    Index best = 0;
    for (Index a = 1; a < q.rows(); ++a)
        if (q(a, col) > q(best, col)) best = a;
    return static_cast<int>(best);
}

}  // namespace ebnn::rl
