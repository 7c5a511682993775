#pragma once
// A trainable differentiable model: fits values and (optionally) slopes,
// minimising  E = sum_i ||f(x_i) - y_i||^2 + alpha_i ||df/dx(x_i) - S_i||_F^2 .
#include <iosfwd>
#include <string>

#include "ebnn/model.hpp"
#include "ebnn/training_set.hpp"

namespace ebnn {

/// What one call to fit() did. Losses are means over examples.
struct FitReport {
    int epochs = 0;
    double value_loss = 0.0;       ///< final training value loss
    double slope_loss = 0.0;       ///< final training slope loss (alpha-weighted)
    double validation_loss = 0.0;  ///< final held-out loss; NaN without a split
    bool early_stopped = false;
};

class EBNN_API Approximator : public DifferentiableModel {
public:
    ~Approximator() override;  // defined in the core: see export.hpp

    /// Whether fit() uses slope targets. One that does not ignores them.
    virtual bool supports_slopes() const = 0;

    /// Fit to `data` (which must match input_dim/output_dim). Deterministic
    /// given the construction seed and the sequence of calls. Throws
    /// NumericalError if the loss becomes NaN or infinite.
    virtual FitReport fit(const TrainingSet& data) = 0;

    /// Write the learned state (not the parameters block) as bytes.
    virtual void save(std::ostream& out) const = 0;
    /// Read what save() wrote. Strong guarantee: on any error throws
    /// ModelFileError and leaves *this unchanged.
    virtual void load(std::istream& in) = 0;
};

}  // namespace ebnn
