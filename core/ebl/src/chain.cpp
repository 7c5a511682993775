#include "ebnn/chain.hpp"

#include <numeric>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn {
namespace {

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
    }
    Index input_dim() const override { return stages_.front()->input_dim(); }
    Index output_dim() const override { return stages_.back()->output_dim(); }

    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override {
        Matrix current = X;
        for (std::size_t k = 0; k + 1 < stages_.size(); ++k) {
            Matrix next(stages_[k]->output_dim(), X.cols());
            stages_[k]->predict_batch(current, next);
            current.swap(next);
        }
        stages_.back()->predict_batch(current, Y);
    }

    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                         VectorRef out) const override {
        // Forward, keeping each stage's input; then VJPs from the last stage back.
        std::vector<Vector> inputs;
        inputs.reserve(stages_.size());
        inputs.emplace_back(x);
        for (std::size_t k = 0; k + 1 < stages_.size(); ++k) {
            Vector next(stages_[k]->output_dim());
            stages_[k]->predict_one(inputs.back(), next);
            inputs.push_back(std::move(next));
        }
        Vector cotangent(stages_.back()->input_dim());
        stages_.back()->predict_and_vjp(inputs.back(), v, y, cotangent);
        for (std::size_t k = stages_.size() - 1; k-- > 0;) {
            Vector previous(stages_[k]->input_dim());
            stages_[k]->vjp(inputs[k], cotangent, previous);
            cotangent.swap(previous);
        }
        out = cotangent;
    }

    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        Vector y(output_dim());
        predict_and_vjp(x, v, y, out);
    }

private:
    std::vector<ModelPtr> stages_;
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
        Index row = 0;
        for (const auto& b : branches_) {
            Matrix part(b->output_dim(), X.cols());
            b->predict_batch(X, part);
            Y.middleRows(row, b->output_dim()) = part;
            row += b->output_dim();
        }
    }

    void predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y,
                         VectorRef out) const override {
        out.setZero();
        Vector part_out(input_dim());
        Index row = 0;
        for (const auto& b : branches_) {
            const Index m = b->output_dim();
            Vector part_y(m);
            b->predict_and_vjp(x, v.segment(row, m), part_y, part_out);
            y.segment(row, m) = part_y;
            out += part_out;
            row += m;
        }
    }

    void vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const override {
        out.setZero();
        Vector part_out(input_dim());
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
    Matrix all(outputs_, X.cols());
    model_->predict_batch(X, all);
    for (std::size_t r = 0; r < indices_.size(); ++r) Y.row(static_cast<Index>(r)) = all.row(indices_[r]);
}

void OutputSelection::predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const {
    Vector all(outputs_), padded(outputs_);
    pad(v, padded.data());
    model_->predict_and_vjp(x, padded, all, out);
    for (std::size_t r = 0; r < indices_.size(); ++r) y[static_cast<Index>(r)] = all[indices_[r]];
}

std::shared_ptr<const OutputSelection> select_outputs(ModelPtr model, std::vector<Index> indices) {
    return std::make_shared<OutputSelection>(std::move(model), std::move(indices));
}

}  // namespace ebnn
