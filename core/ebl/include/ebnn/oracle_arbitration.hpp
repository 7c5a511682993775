#pragma once
// The oracle: arbitration that knows how wrong each slope is. Not a method a
// robot could use (it needs the environment's true derivatives,
// ebnn/transition_derivatives.hpp), but meant as a bound for schemes that set
// alpha per example: LOB* (Eq. 1) with the true slope error e in place of delta,
//   alpha = max(0, 1 - e / e_max),
// where e = |P g - g*| is the distance between the extracted target slope g
// (Eq. 7 through the action models) and the true one g* (Eq. 7 through the
// true Jacobians), on the manifold the observations move on (P, see
// rl/true_slopes.hpp), in reward units per observation unit. A perfect
// domain theory gives e = 0 and so alpha = 1 everywhere. Measured, it is not
// an upper bound (examples/oracle/README.md): an absolute error threshold
// trusts the nearly flat slopes and drops the steep, informative ones.
#include <string>

#include "ebnn/arbitration.hpp"

namespace ebnn {

class OracleArbitration final : public ArbitrationPolicy {
public:
    /// Throws ConfigError unless slope_error_max > 0 (and finite).
    explicit OracleArbitration(double slope_error_max);
    /// Throws Error: the oracle needs the true slope error.
    double alpha(double delta) const override;
    double alpha_given_slope_error(double delta, double true_slope_error) const override;
    bool needs_true_slope_error() const override { return true; }
    std::string describe() const override;
    double slope_error_max() const { return slope_error_max_; }

private:
    double slope_error_max_;
};

}  // namespace ebnn
