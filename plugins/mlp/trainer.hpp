#pragma once
// The fit loop: shuffled mini-batches, an optimizer, and early stopping on a
// held-out split (restoring the best epoch's weights).
#include <memory>
#include <vector>

#include "ebnn/approximator.hpp"
#include "ebnn/random.hpp"
#include "network.hpp"
#include "optimizer.hpp"
#include "slope_gradient.hpp"

namespace ebnn::mlp {

/// Training data in the network's (standardised) units.
struct ScaledData;

/// A view of training data (no copy): X input x n, Y output x n, S
/// (output * input) x n or empty (no slopes), alpha n or empty.
struct DataView {
    ConstMatrixRef X, Y, S;
    ConstVectorRef alpha;
    bool has_slopes() const { return S.size() > 0; }
};

struct ScaledData {
    Matrix X, Y;   ///< input x n, output x n
    Matrix S;      ///< (output * input) x n, or empty: no slopes
    Vector alpha;  ///< n, or empty
    bool has_slopes() const { return S.size() > 0; }
    operator DataView() const { return {X, Y, S, alpha}; }
};

struct TrainOptions {
    OptimizerOptions optimizer;
    Index batch_size = 32;
    int epochs = 500;
    int patience = 50;
};

/// Mini-batch inputs and targets (grow-only); examples with slope weight > 0
/// go first. Slopes are not copied: the batch names their columns in the data.
class Gather {
public:
    void reserve(const DataView& d, Index capacity);
    void fill(const DataView& d, const Index* idx, Index n);
    Batch batch(const DataView& d) const;

private:
    Matrix X_, Y_;
    Vector alpha_;
    std::vector<Index> columns_;  // data column of each slope example
    Index count_ = 0, slope_count_ = 0;
};

/// The fit loop's buffers, kept by a model across fits (grow-only), so that
/// repeated fits of similar size allocate nothing. Not state: a copy starts empty.
struct TrainScratch {
    GradientWorkspace ws;
    Gather gather;
    Vector grad, best_params;
    std::vector<Index> order;
    std::unique_ptr<Optimizer> optimizer;
    OptimizerOptions optimizer_options;

    TrainScratch() = default;
    TrainScratch(const TrainScratch&) {}
    TrainScratch& operator=(const TrainScratch&) { return *this; }
    TrainScratch(TrainScratch&&) = default;
    TrainScratch& operator=(TrainScratch&&) = default;
};

/// Mean value and slope losses of `net` over the examples `idx` of `data`.
Losses mean_losses(const Network& net, const DataView& data, const std::vector<Index>& idx,
                   TrainScratch& scratch);
Losses mean_losses(const Network& net, const DataView& data, const std::vector<Index>& idx);

/// Whether train() ends with a pass over the training examples for the
/// report's value_loss and slope_loss. A caller that evaluates the final
/// losses itself (MlpApproximator::fit, in the caller's units) skips it;
/// the weights are the same either way.
enum class FinalLosses { report, skip };

/// Trains `net` on the examples `train` of `data`, stopping early on the
/// examples `validation` (none: every epoch runs, validation_loss is NaN).
/// Reported losses are means, in the units of `data`, after the last (or the
/// restored best) epoch (0 with FinalLosses::skip). Throws NumericalError on
/// a NaN/inf loss or weights.
FitReport train(Network& net, const DataView& data, const std::vector<Index>& train,
                const std::vector<Index>& validation, const TrainOptions& options, Rng& shuffle,
                TrainScratch& scratch, FinalLosses final_losses = FinalLosses::report);
FitReport train(Network& net, const DataView& data, const std::vector<Index>& train,
                const std::vector<Index>& validation, const TrainOptions& options, Rng& shuffle);

}  // namespace ebnn::mlp
