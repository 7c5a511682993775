#pragma once
// Q(s, a): one approximator per action (input obs_dim, output 1), as in the
// paper. Q is 0 everywhere until an action's approximator is first fitted.
//
// The approximators see values and slopes divided by value_scale (pay-offs
// are +-100, approximators are happier near unit scale); everything this
// class returns is in reward units.
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "ebnn/approximator.hpp"

namespace ebnn::rl {

class QFunction {
public:
    /// Trainable: one approximator per action. `source` names them in errors,
    /// e.g. "plugin 'mlp'".
    QFunction(std::vector<std::shared_ptr<Approximator>> approximators, double value_scale,
              std::string source = "the Q approximator");
    /// Fixed: Q_a(s) = value_scale * models[a](s), already "fitted" (tests, tools).
    static QFunction fixed(std::vector<std::shared_ptr<const DifferentiableModel>> models,
                           double value_scale = 1.0);

    int action_count() const { return static_cast<int>(models_.size()); }
    Index observation_dim() const { return obs_dim_; }
    double value_scale() const { return value_scale_; }
    bool fitted(int action) const { return fitted_[static_cast<std::size_t>(action)]; }
    bool supports_slopes() const;
    /// Action `action`'s trainable approximator (to save it); null for a fixed Q.
    std::shared_ptr<const Approximator> approximator(int action) const;
    double lower_bound() const { return lo_; }  ///< set_bounds' lo (-infinity: none)
    double upper_bound() const { return hi_; }  ///< set_bounds' hi (+infinity: none)

    /// Clamp every value to [lo, hi]: the range the true Q can take (with
    /// pay-offs of +-100 only at the end, |Q| <= 100). Where a value is
    /// clamped its gradient is 0, so values and slopes stay one function. It
    /// keeps an approximator that extrapolates with slopes (Taylor) from
    /// feeding runaway values back into the targets. Default: no bounds.
    void set_bounds(double lo, double hi);

    /// Q (action_count x n) for the states S (obs_dim x n). A NaN or infinite
    /// prediction is a NumericalError naming the source, the action and the state.
    void values(ConstMatrixRef S, MatrixRef Q) const;
    /// out = d Q(s, a) / d s (zero before the first fit and where clamped).
    void gradient(int action, ConstVectorRef s, VectorRef out) const;
    /// Out.col(i) = gradient(action, S.col(i)) for the states S (obs_dim x n),
    /// bit for bit: the bounds rule is gradient()'s (each state's own
    /// prediction), and the VJPs are one vjp_batch call when the model's batch
    /// is exact (DifferentiableModel::vjp_batch_exact), else one vjp per state.
    void gradients(int action, ConstMatrixRef S, MatrixRef Out) const;

    /// Fit Q_a to `data` given in reward units (values 1 x n, slopes 1*obs x n).
    /// The set is taken by value and rescaled in place: move it in (as the
    /// learner does) and nothing is copied.
    FitReport fit(int action, TrainingSet data);

private:
    QFunction() = default;
    [[noreturn]] void throw_not_finite(int action, ConstMatrixRef S, const Eigen::Ref<const Matrix>& row) const;
    std::vector<std::shared_ptr<const DifferentiableModel>> models_;
    std::vector<std::shared_ptr<Approximator>> trainable_;
    std::vector<bool> fitted_;
    Index obs_dim_ = 0;
    std::string source_ = "the Q approximator";
    double value_scale_ = 1.0;
    double lo_ = -std::numeric_limits<double>::infinity();
    double hi_ = std::numeric_limits<double>::infinity();
};

/// argmax_a of column `col` of a Q matrix; ties go to the lowest index.
int greedy_action(const Matrix& q, Index col);

}  // namespace ebnn::rl
