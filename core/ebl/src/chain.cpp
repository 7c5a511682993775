#include "ebnn/chain.hpp"

#include <algorithm>
#include <new>
#include <numeric>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn {
namespace {

/// `doubles` rounded up so that the next piece starts aligned as a Matrix's
/// own storage would be: where Eigen's vectorised loops start (so which
/// elements they round by the scalar path) must not depend on the buffers.
std::size_t aligned_size(Index doubles) {
    constexpr std::size_t kAlign = EIGEN_MAX_ALIGN_BYTES / sizeof(double);
    return (static_cast<std::size_t>(doubles) + kAlign - 1) / kAlign * kAlign;
}

/// Scratch memory of the calling thread for the stages' intermediate values,
/// taken and given back in stack order (chains nest: a stage may itself be a
/// chain). Blocks are never moved or freed, so memory handed out stays valid
/// while later requests grow the arena; once a thread has seen its largest
/// chain evaluation, no call allocates (model.hpp's hot-path rule).
class Arena {
public:
    /// Memory taken through a Frame is given back when the Frame ends.
    class Frame {
    public:
        Frame() : arena_(instance()), block_(arena_.block_), used_(arena_.used_) {}
        ~Frame() {
            arena_.block_ = block_;
            arena_.used_ = used_;
        }
        Frame(const Frame&) = delete;
        Frame& operator=(const Frame&) = delete;
        Eigen::Map<Matrix> matrix(Index rows, Index cols) { return {arena_.take(rows * cols), rows, cols}; }
        Eigen::Map<Vector> vector(Index size) { return {arena_.take(size), size}; }

    private:
        Arena& arena_;
        std::size_t block_, used_;
    };

private:
    static Arena& instance() {
        thread_local Arena arena;
        return arena;
    }

    double* take(Index doubles) {
        const std::size_t n = aligned_size(doubles);
        while (block_ < blocks_.size() && blocks_[block_].size() - used_ < n) {
            ++block_;
            used_ = 0;
        }
        if (block_ == blocks_.size()) {
            const std::size_t last = blocks_.empty() ? 0 : blocks_.back().size();
            blocks_.emplace_back(std::max({n, 2 * last, std::size_t{1024}}));
            used_ = 0;
        }
        double* p = blocks_[block_].data() + used_;
        used_ += n;
        return p;
    }

    std::vector<std::vector<double, Eigen::aligned_allocator<double>>> blocks_;
    std::size_t block_ = 0, used_ = 0;
};

class Sequence final : public DifferentiableModel {
public:
    explicit Sequence(std::vector<ModelPtr> stages) : stages_(std::move(stages)) {
        if (stages_.empty()) throw DimensionError("sequence: needs at least one stage");
        for (std::size_t k = 0; k < stages_.size(); ++k) {
            if (!stages_[k]) throw DimensionError("sequence: stage " + std::to_string(k) + " is null");
            if (k > 0 && stages_[k]->input_dim() != stages_[k - 1]->output_dim())
                throw DimensionError("sequence: stage " + std::to_string(k) + " expects " +
                                     std::to_string(stages_[k]->input_dim()) +
                                     " inputs but stage " + std::to_string(k - 1) + " gives " +
                                     std::to_string(stages_[k - 1]->output_dim()));
        }
        input_starts_.assign(stages_.size(), 0);
        for (std::size_t k = 2; k < stages_.size(); ++k)
            input_starts_[k] = input_starts_[k - 1] + static_cast<Index>(aligned_size(stages_[k - 2]->output_dim()));
    }
    Index input_dim() const override { return stages_.front()->input_dim(); }
    Index output_dim() const override { return stages_.back()->output_dim(); }

    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        Arena::Frame frame;
        auto first = frame.matrix(X.rows(), X.cols());
        first = X;  // each stage reads aligned, contiguous memory
        Eigen::Map<const Matrix> current(first.data(), first.rows(), first.cols());
        for (std::size_t k = 0; k + 1 < stages_.size(); ++k) {
            auto next = frame.matrix(stages_[k]->output_dim(), X.cols());
            stages_[k]->predict_batch(current, next);
            new (&current) Eigen::Map<const Matrix>(next.data(), next.rows(), next.cols());
        }
        stages_.back()->predict_batch(current, Y);
    }

    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                         VectorRef out) const override {
        // Forward, keeping each stage's input (back to back in one buffer:
        // stage k > 0 reads the output of stage k - 1); then VJPs from the
        // last stage back.
        Arena::Frame frame;
        const std::size_t K = stages_.size();
        const Index kept_size = input_starts_.back() + static_cast<Index>(aligned_size(stages_[K >= 2 ? K - 2 : 0]->output_dim()));
        auto x_copy = frame.vector(x.size());
        x_copy = x;  // each stage reads aligned memory
        double* kept = frame.vector(kept_size).data();
        const std::vector<Index>& starts = input_starts_;
        auto input = [&](std::size_t k) {
            return Eigen::Map<const Vector>(k == 0 ? x_copy.data() : kept + starts[k], stages_[k]->input_dim());
        };
        for (std::size_t k = 0; k + 1 < K; ++k) {
            Eigen::Map<Vector> next(kept + starts[k + 1], stages_[k]->output_dim());
            stages_[k]->predict_one(input(k), next);
        }
        auto cotangent = frame.vector(stages_.back()->input_dim());
        stages_.back()->predict_and_vjp(input(K - 1), v, y, cotangent);
        for (std::size_t k = K - 1; k-- > 0;) {
            auto previous = frame.vector(stages_[k]->input_dim());
            stages_[k]->vjp(input(k), cotangent, previous);
            new (&cotangent) Eigen::Map<Vector>(previous.data(), previous.size());
        }
        out = cotangent;
    }

    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        Arena::Frame frame;
        auto y = frame.vector(output_dim());
        predict_and_vjp(x, v, y, out);
    }

private:
    std::vector<ModelPtr> stages_;
    // Where stage k's input starts in predict_and_vjp's buffer (k > 0).
    std::vector<Index> input_starts_;
};

class Parallel final : public DifferentiableModel {
public:
    explicit Parallel(std::vector<ModelPtr> branches) : branches_(std::move(branches)) {
        if (branches_.empty()) throw DimensionError("parallel: needs at least one branch");
        for (std::size_t k = 0; k < branches_.size(); ++k) {
            if (!branches_[k]) throw DimensionError("parallel: branch " + std::to_string(k) + " is null");
            if (branches_[k]->input_dim() != branches_[0]->input_dim())
                throw DimensionError("parallel: branch " + std::to_string(k) + " expects " +
                                     std::to_string(branches_[k]->input_dim()) +
                                     " inputs, branch 0 expects " +
                                     std::to_string(branches_[0]->input_dim()));
            output_dim_ += branches_[k]->output_dim();
        }
    }
    Index input_dim() const override { return branches_.front()->input_dim(); }
    Index output_dim() const override { return output_dim_; }

    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        Arena::Frame frame;
        Index row = 0;
        for (const auto& b : branches_) {
            auto part = frame.matrix(b->output_dim(), X.cols());
            b->predict_batch(X, part);
            Y.middleRows(row, b->output_dim()) = part;
            row += b->output_dim();
        }
    }

    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                         VectorRef out) const override {
        Arena::Frame frame;
        out.setZero();
        auto part_out = frame.vector(input_dim());
        Index row = 0;
        for (const auto& b : branches_) {
            const Index m = b->output_dim();
            auto part_y = frame.vector(m);
            b->predict_and_vjp(x, v.segment(row, m), part_y, part_out);
            y.segment(row, m) = part_y;
            out += part_out;
            row += m;
        }
    }

    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        Arena::Frame frame;
        out.setZero();
        auto part_out = frame.vector(input_dim());
        Index row = 0;
        for (const auto& b : branches_) {
            b->vjp(x, v.segment(row, b->output_dim()), part_out);
            out += part_out;
            row += b->output_dim();
        }
    }

private:
    std::vector<ModelPtr> branches_;
    Index output_dim_ = 0;
};

class Selection final : public DifferentiableModel {
public:
    Selection(Index input_dim, std::vector<Index> indices)
        : input_dim_(input_dim), indices_(std::move(indices)) {
        for (Index i : indices_)
            if (i < 0 || i >= input_dim_)
                throw DimensionError("select_inputs: index " + std::to_string(i) +
                                     " is outside an input of size " + std::to_string(input_dim_));
    }
    Index input_dim() const override { return input_dim_; }
    Index output_dim() const override { return static_cast<Index>(indices_.size()); }

    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        for (std::size_t r = 0; r < indices_.size(); ++r) Y.row(static_cast<Index>(r)) = X.row(indices_[r]);
    }
    void vjp(ConstVectorRef, ConstVectorRef v, VectorRef out) const override {
        out.setZero();
        for (std::size_t r = 0; r < indices_.size(); ++r) out[indices_[r]] += v[static_cast<Index>(r)];
    }

private:
    Index input_dim_;
    std::vector<Index> indices_;
};

}  // namespace

ModelPtr sequence(std::vector<ModelPtr> stages) {
    return std::make_shared<Sequence>(std::move(stages));
}

ModelPtr parallel(std::vector<ModelPtr> branches) {
    return std::make_shared<Parallel>(std::move(branches));
}

ModelPtr select_inputs(Index input_dim, std::vector<Index> indices) {
    return std::make_shared<Selection>(input_dim, std::move(indices));
}

OutputSelection::OutputSelection(ModelPtr model, std::vector<Index> indices)
    : model_(std::move(model)), indices_(std::move(indices)) {
    if (!model_) throw DimensionError("select_outputs: the model is null");
    outputs_ = model_->output_dim();
    std::vector<bool> taken(static_cast<std::size_t>(outputs_), false);
    for (Index i : indices_) {
        if (i < 0 || i >= outputs_)
            throw DimensionError("select_outputs: index " + std::to_string(i) + " is outside an output of size " +
                                 std::to_string(outputs_));
        if (taken[static_cast<std::size_t>(i)])
            throw DimensionError("select_outputs: index " + std::to_string(i) + " is selected twice");
        taken[static_cast<std::size_t>(i)] = true;
    }
}

void OutputSelection::predict_batch(ConstMatrixRef X, MatrixRef Y) const {
    Arena::Frame frame;
    auto all = frame.matrix(outputs_, X.cols());
    model_->predict_batch(X, all);
    for (std::size_t r = 0; r < indices_.size(); ++r) Y.row(static_cast<Index>(r)) = all.row(indices_[r]);
}

void OutputSelection::predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const {
    Arena::Frame frame;
    auto all = frame.vector(outputs_);
    auto padded = frame.vector(outputs_);
    pad(v, padded.data());
    model_->predict_and_vjp(x, padded, all, out);
    for (std::size_t r = 0; r < indices_.size(); ++r) y[static_cast<Index>(r)] = all[indices_[r]];
}

void OutputSelection::vjp_batch(ConstMatrixRef X, ConstMatrixRef V, MatrixRef Out) const {
    Arena::Frame frame;
    auto padded = frame.matrix(outputs_, X.cols());
    for (Index i = 0; i < X.cols(); ++i) pad(V.col(i), padded.col(i).data());
    model_->vjp_batch(X, padded, Out);
}

void OutputSelection::vjp_wide(ConstVectorRef x, ConstVectorRef v, VectorRef out) const {
    Arena::Frame frame;  // outputs_ > kStackOutputs only
    auto padded = frame.vector(outputs_);
    pad(v, padded.data());
    model_->vjp(x, padded, out);
}

std::shared_ptr<const OutputSelection> select_outputs(ModelPtr model, std::vector<Index> indices) {
    return std::make_shared<OutputSelection>(std::move(model), std::move(indices));
}

}  // namespace ebnn
