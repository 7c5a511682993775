#pragma once
// The fit loop: shuffled mini-batches, an optimizer, and early stopping on a
// held-out split (restoring the best epoch's weights).
#include <vector>

#include "ebnn/approximator.hpp"
#include "ebnn/random.hpp"
#include "network.hpp"
#include "optimizer.hpp"
#include "slope_gradient.hpp"

namespace ebnn::mlp {

/// Training data in the network's (standardised) units.
struct ScaledData {
    Matrix X, Y;   ///< input x n, output x n
    Matrix S;      ///< (output * input) x n, or empty: no slopes
    Vector alpha;  ///< n, or empty
    bool has_slopes() const { return S.size() > 0; }
};

struct TrainOptions {
    OptimizerOptions optimizer;
    Index batch_size = 32;
    int epochs = 500;
    int patience = 50;
};

/// Mean value and slope losses of `net` over the examples `idx` of `data`.
Losses mean_losses(const Network& net, const ScaledData& data, const std::vector<Index>& idx);

/// Trains `net` on the examples `train` of `data`, stopping early on the
/// examples `validation` (none: every epoch runs, validation_loss is NaN).
/// Reported losses are means, in the units of `data`, after the last (or the
/// restored best) epoch. Throws NumericalError on a NaN/inf loss.
FitReport train(Network& net, const ScaledData& data, const std::vector<Index>& train,
                const std::vector<Index>& validation, const TrainOptions& options, Rng& shuffle);

}  // namespace ebnn::mlp
