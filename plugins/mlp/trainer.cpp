#include "trainer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ebnn/error.hpp"
#include "slope_gradient.hpp"

namespace ebnn::mlp {
namespace {

/// Evaluation works in chunks of this many examples, whatever the batch size,
/// so mean_losses and the fit loop agree bit for bit.
constexpr Index kEvalChunk = 256;

/// Mean losses over `idx`, in chunks of kEvalChunk (ws and g hold that many).
Losses evaluate(const Network& net, const DataView& d, const std::vector<Index>& idx, Gather& g,
                GradientWorkspace& ws) {
    Losses sum;
    for (std::size_t start = 0; start < idx.size(); start += static_cast<std::size_t>(kEvalChunk)) {
        const Index n = std::min<Index>(kEvalChunk, static_cast<Index>(idx.size() - start));
        g.fill(d, idx.data() + start, n);
        const Losses l = batch_loss(net, g.batch(d), ws, nullptr);
        sum.value += l.value;
        sum.slope += l.slope;
    }
    const auto n = static_cast<double>(std::max<std::size_t>(1, idx.size()));
    return {sum.value / n, sum.slope / n};
}

bool same_options(const OptimizerOptions& a, const OptimizerOptions& b) {
    return a.kind == b.kind && a.learning_rate == b.learning_rate && a.momentum == b.momentum &&
           a.beta1 == b.beta1 && a.beta2 == b.beta2 && a.epsilon == b.epsilon;
}

/// A zero-state optimizer, reused when it fits.
Optimizer& fresh_optimizer(TrainScratch& s, const OptimizerOptions& o, Index size) {
    if (s.optimizer && s.optimizer->size() == size && same_options(s.optimizer_options, o)) {
        s.optimizer->reset();
    } else {
        s.optimizer = make_optimizer(o, size);
        s.optimizer_options = o;
    }
    return *s.optimizer;
}

void require_finite(double loss, int epoch, const char* what) {
    if (!std::isfinite(loss))
        throw NumericalError("mlp: the " + std::string(what) + " loss became " +
                             (std::isnan(loss) ? "NaN" : "infinite") + " in epoch " +
                             std::to_string(epoch) +
                             " (learning rate too high, or targets too large?)");
}

}  // namespace

void Gather::reserve(const DataView& d, Index capacity) {
    if (X_.rows() != d.X.rows() || X_.cols() < capacity) X_.resize(d.X.rows(), capacity);
    if (Y_.rows() != d.Y.rows() || Y_.cols() < capacity) Y_.resize(d.Y.rows(), capacity);
    if (d.has_slopes() && alpha_.size() < capacity) {
        alpha_.resize(capacity);
        columns_.resize(static_cast<std::size_t>(capacity));
    }
}

void Gather::fill(const DataView& d, const Index* idx, Index n) {
    count_ = n;
    slope_count_ = 0;
    if (d.has_slopes())
        for (Index k = 0; k < n; ++k)
            if (d.alpha[idx[k]] > 0) {
                X_.col(slope_count_) = d.X.col(idx[k]);
                Y_.col(slope_count_) = d.Y.col(idx[k]);
                alpha_[slope_count_] = d.alpha[idx[k]];
                columns_[static_cast<std::size_t>(slope_count_)] = idx[k];
                ++slope_count_;
            }
    Index c = slope_count_;
    for (Index k = 0; k < n; ++k)
        if (!d.has_slopes() || !(d.alpha[idx[k]] > 0)) {
            X_.col(c) = d.X.col(idx[k]);
            Y_.col(c) = d.Y.col(idx[k]);
            ++c;
        }
}

Batch Gather::batch(const DataView& d) const {
    return {X_.leftCols(count_), Y_.leftCols(count_), d.S, alpha_.head(slope_count_),
            columns_.data()};
}

Losses mean_losses(const Network& net, const DataView& data, const std::vector<Index>& idx,
                   TrainScratch& scratch) {
    if (idx.empty()) return {};
    const Index capacity = std::min<Index>(kEvalChunk, static_cast<Index>(idx.size()));
    scratch.ws.reserve(net, capacity, data.has_slopes());
    scratch.gather.reserve(data, capacity);
    return evaluate(net, data, idx, scratch.gather, scratch.ws);
}

Losses mean_losses(const Network& net, const DataView& data, const std::vector<Index>& idx) {
    TrainScratch scratch;
    return mean_losses(net, data, idx, scratch);
}

FitReport train(Network& net, const DataView& data, const std::vector<Index>& train_idx,
                const std::vector<Index>& validation, const TrainOptions& options, Rng& shuffle) {
    TrainScratch scratch;
    return train(net, data, train_idx, validation, options, shuffle, scratch);
}

FitReport train(Network& net, const DataView& data, const std::vector<Index>& train_idx,
                const std::vector<Index>& validation, const TrainOptions& options, Rng& shuffle,
                TrainScratch& scratch, FinalLosses final_losses) {
    FitReport report;
    report.validation_loss = std::numeric_limits<double>::quiet_NaN();
    if (train_idx.empty()) return report;

    const auto count = [](const std::vector<Index>& v) { return static_cast<Index>(v.size()); };
    const Index capacity = std::min<Index>(options.batch_size, count(train_idx));
    const Index eval = std::min<Index>(kEvalChunk, std::max(count(train_idx), count(validation)));
    GradientWorkspace& ws = scratch.ws;
    Gather& gather = scratch.gather;
    ws.reserve(net, std::max(capacity, eval), data.has_slopes());
    gather.reserve(data, std::max(capacity, eval));
    Optimizer& optimizer = fresh_optimizer(scratch, options.optimizer, net.num_parameters());
    Vector& grad = scratch.grad;
    grad.resize(net.num_parameters());
    std::vector<Index>& order = scratch.order;
    order.assign(train_idx.begin(), train_idx.end());

    const bool stop_early = !validation.empty();
    double best = std::numeric_limits<double>::infinity();
    Vector& best_params = scratch.best_params;
    best_params = net.parameters();
    int since_best = 0;

    for (int epoch = 1; epoch <= options.epochs; ++epoch) {
        shuffle.shuffle(order.begin(), order.end());
        double epoch_loss = 0.0;
        for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(capacity)) {
            const Index n = std::min<Index>(capacity, static_cast<Index>(order.size() - start));
            gather.fill(data, order.data() + start, n);
            grad.setZero();
            const Losses l = batch_loss(net, gather.batch(data), ws, &grad);
            epoch_loss += l.value + l.slope;
            grad /= static_cast<double>(n);  // the gradient of the batch mean
            optimizer.step(net.parameters(), grad);
        }
        require_finite(epoch_loss, epoch, "training");
        report.epochs = epoch;
        if (!stop_early) continue;
        const Losses v = evaluate(net, data, validation, gather, ws);
        const double total = v.value + v.slope;
        require_finite(total, epoch, "validation");
        if (total < best) {
            best = total;
            best_params = net.parameters();
            since_best = 0;
        } else if (++since_best >= options.patience) {
            report.early_stopped = true;
            break;
        }
    }
    if (stop_early) {
        net.parameters() = best_params;
        report.validation_loss = best;
    }
    if (!net.parameters().allFinite())
        throw NumericalError("mlp: weights became NaN or infinite in training");
    if (final_losses == FinalLosses::skip) return report;
    const Losses t = evaluate(net, data, train_idx, gather, ws);
    require_finite(t.value + t.slope, report.epochs, "training");
    report.value_loss = t.value;
    report.slope_loss = t.slope;
    return report;
}

}  // namespace ebnn::mlp
