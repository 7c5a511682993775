#pragma once
// Arbitration: how much to trust the slopes of one explanation.
// alpha weighs the slope term of the fit for one example (paper Eq. 1).
#include <memory>
#include <string>


namespace ebnn {

class ArbitrationPolicy {
public:
    virtual ~ArbitrationPolicy() = default;
    /// Slope weight for an example whose explanation erred by `delta` (>= 0).
    virtual double alpha(double delta) const = 0;
    /// Human-readable, e.g. "LOB*(delta_max=0.5)".
    virtual std::string describe() const = 0;
    /// Whether alpha needs the example's true slope error (OracleArbitration,
    /// oracle_arbitration.hpp): the learner then computes it from the
    /// environment's true derivatives and calls alpha_given_slope_error.
    virtual bool needs_true_slope_error() const { return false; }
    /// Slope weight given delta and the true slope error (>= 0); by default
    /// the error is not looked at.
    virtual double alpha_given_slope_error(double delta, double /*true_slope_error*/) const { return alpha(delta); }
};

/// LOB*: alpha = max(0, 1 - delta/delta_max)  (paper Eq. 1).
class LobStar final : public ArbitrationPolicy {
public:
    explicit LobStar(double delta_max);
    double alpha(double delta) const override;
    std::string describe() const override;
    double delta_max() const { return delta_max_; }

private:
    double delta_max_;
};

/// The same alpha for every example, whatever its error (paper Fig. 17).
class StaticAlpha final : public ArbitrationPolicy {
public:
    explicit StaticAlpha(double alpha);
    double alpha(double delta) const override;
    std::string describe() const override;

private:
    double alpha_;
};

/// alpha = 0: slopes are ignored; plain inductive learning.
class PureInduction final : public ArbitrationPolicy {
public:
    double alpha(double delta) const override;
    std::string describe() const override;
};

/// Which policy, with its one parameter (the others are unused).
struct ArbitrationSettings {
    enum class Policy { lob_star, static_alpha, induction, oracle } policy = Policy::lob_star;
    double delta_max = 0.05;       ///< LOB*
    double alpha = 1.0;            ///< static
    double slope_error_max = 1.0;  ///< oracle
};

/// The policy `settings` name. Throws ConfigError for a parameter out of
/// range (LobStar, StaticAlpha), naming `context`.
std::unique_ptr<ArbitrationPolicy> make_arbitration(const ArbitrationSettings& settings,
                                                    const std::string& context = "arbitration");

}  // namespace ebnn
