#include "trainer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ebnn/error.hpp"
#include "slope_gradient.hpp"

namespace ebnn::mlp {
namespace {

/// Mini-batch buffers; examples with slope weight > 0 go first.
struct Gather {
    Matrix X, Y, S;
    Vector alpha;
    Index count = 0, slope_count = 0;

    void reserve(const ScaledData& d, Index capacity) {
        X.resize(d.X.rows(), capacity);
        Y.resize(d.Y.rows(), capacity);
        S.resize(d.has_slopes() ? d.S.rows() : 0, d.has_slopes() ? capacity : 0);
        alpha.resize(d.has_slopes() ? capacity : 0);
    }

    void fill(const ScaledData& d, const Index* idx, Index n) {
        count = n;
        slope_count = 0;
        if (d.has_slopes())
            for (Index k = 0; k < n; ++k)
                if (d.alpha[idx[k]] > 0) {
                    X.col(slope_count) = d.X.col(idx[k]);
                    Y.col(slope_count) = d.Y.col(idx[k]);
                    S.col(slope_count) = d.S.col(idx[k]);
                    alpha[slope_count] = d.alpha[idx[k]];
                    ++slope_count;
                }
        Index c = slope_count;
        for (Index k = 0; k < n; ++k)
            if (!d.has_slopes() || !(d.alpha[idx[k]] > 0)) {
                X.col(c) = d.X.col(idx[k]);
                Y.col(c) = d.Y.col(idx[k]);
                ++c;
            }
    }

    Batch batch() const {
        return {X.leftCols(count), Y.leftCols(count), S.leftCols(slope_count),
                alpha.head(slope_count)};
    }
};

/// Mean losses over `idx`, in chunks of the workspace's capacity.
Losses evaluate(const Network& net, const ScaledData& d, const std::vector<Index>& idx,
                Gather& g, GradientWorkspace& ws) {
    Losses sum;
    for (std::size_t start = 0; start < idx.size(); start += static_cast<std::size_t>(ws.capacity())) {
        const Index n = std::min<Index>(ws.capacity(), static_cast<Index>(idx.size() - start));
        g.fill(d, idx.data() + start, n);
        const Losses l = batch_loss(net, g.batch(), ws, nullptr);
        sum.value += l.value;
        sum.slope += l.slope;
    }
    const auto n = static_cast<double>(std::max<std::size_t>(1, idx.size()));
    return {sum.value / n, sum.slope / n};
}

void require_finite(double loss, int epoch, const char* what) {
    if (!std::isfinite(loss))
        throw NumericalError("mlp: the " + std::string(what) + " loss became " +
                             (std::isnan(loss) ? "NaN" : "infinite") + " in epoch " +
                             std::to_string(epoch) +
                             " (learning rate too high, or targets too large?)");
}

}  // namespace

Losses mean_losses(const Network& net, const ScaledData& data, const std::vector<Index>& idx) {
    if (idx.empty()) return {};
    const Index capacity = std::min<Index>(256, static_cast<Index>(idx.size()));
    GradientWorkspace ws;
    ws.reserve(net, capacity, data.has_slopes());
    Gather gather;
    gather.reserve(data, capacity);
    return evaluate(net, data, idx, gather, ws);
}

FitReport train(Network& net, const ScaledData& data, const std::vector<Index>& train_idx,
                const std::vector<Index>& validation, const TrainOptions& options, Rng& shuffle) {
    FitReport report;
    report.validation_loss = std::numeric_limits<double>::quiet_NaN();
    if (train_idx.empty()) return report;

    const Index capacity = std::min<Index>(options.batch_size, static_cast<Index>(train_idx.size()));
    GradientWorkspace ws;
    ws.reserve(net, capacity, data.has_slopes());
    Gather gather;
    gather.reserve(data, capacity);
    auto optimizer = make_optimizer(options.optimizer, net.num_parameters());
    Vector grad(net.num_parameters());
    std::vector<Index> order = train_idx;

    const bool stop_early = !validation.empty();
    double best = std::numeric_limits<double>::infinity();
    Vector best_params = net.parameters();
    int since_best = 0;

    for (int epoch = 1; epoch <= options.epochs; ++epoch) {
        shuffle.shuffle(order.begin(), order.end());
        double epoch_loss = 0.0;
        for (std::size_t start = 0; start < order.size(); start += static_cast<std::size_t>(capacity)) {
            const Index n = std::min<Index>(capacity, static_cast<Index>(order.size() - start));
            gather.fill(data, order.data() + start, n);
            grad.setZero();
            const Losses l = batch_loss(net, gather.batch(), ws, &grad);
            epoch_loss += l.value + l.slope;
            grad /= static_cast<double>(n);  // the gradient of the batch mean
            optimizer->step(net.parameters(), grad);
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
    const Losses t = evaluate(net, data, train_idx, gather, ws);
    require_finite(t.value + t.slope, report.epochs, "training");
    if (!net.parameters().allFinite())
        throw NumericalError("mlp: weights became NaN or infinite in training");
    report.value_loss = t.value;
    report.slope_loss = t.slope;
    return report;
}

}  // namespace ebnn::mlp
