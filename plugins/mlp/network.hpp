#pragma once
// A fully connected feed-forward network: parameters, forward pass, VJP and
// input Jacobian. Layer l (0-based) maps a_{l} (sizes[l]) to
// a_{l+1} = act_l(W_l a_l + b_l) (sizes[l+1]). All parameters live in one
// flat vector (per layer: W_l column-major, then b_l), so optimizers and
// early stopping treat them as one block.
//
// Const methods take caller-provided scratch memory: they never allocate and
// are safe to call from several threads on one network.
#include <algorithm>
#include <string>
#include <vector>

#include "activation_kind.hpp"
#include "batch_passes.hpp"
#include "ebnn/random.hpp"
#include "ebnn/types.hpp"

namespace ebnn::mlp {

/// "linear" | "sigmoid" | "tanh"; throws ConfigError otherwise.
Activation parse_activation(const std::string& name);
const char* to_string(Activation a);

class Network {
public:
    Network() = default;
    /// sizes = {input, hidden..., output}; at least two entries.
    Network(std::vector<Index> sizes, Activation hidden, Activation output);

    Index input_dim() const { return sizes_.front(); }
    Index output_dim() const { return sizes_.back(); }
    int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }
    const std::vector<Index>& sizes() const { return sizes_; }
    Index max_width() const { return max_width_; }
    Activation hidden_activation() const { return hidden_; }
    Activation output_activation() const { return output_; }
    Activation activation(int layer) const { return layer + 1 == num_layers() ? output_ : hidden_; }

    Vector& parameters() { return params_; }
    const Vector& parameters() const { return params_; }
    Index num_parameters() const { return params_.size(); }

    Eigen::Map<Matrix> weight(int l) { return weight_in(params_.data(), l); }
    Eigen::Map<const Matrix> weight(int l) const { return weight_in(params_.data(), l); }
    Eigen::Map<Vector> bias(int l) { return bias_in(params_.data(), l); }
    Eigen::Map<const Vector> bias(int l) const { return bias_in(params_.data(), l); }
    /// The same layout over another flat vector (e.g. a gradient).
    Eigen::Map<Matrix> weight_in(double* flat, int l) const {
        return {flat + offsets_[l], sizes_[l + 1], sizes_[l]};
    }
    Eigen::Map<const Matrix> weight_in(const double* flat, int l) const {
        return {flat + offsets_[l], sizes_[l + 1], sizes_[l]};
    }
    Eigen::Map<Vector> bias_in(double* flat, int l) const {
        return {flat + offsets_[l] + sizes_[l + 1] * sizes_[l], sizes_[l + 1]};
    }
    Eigen::Map<const Vector> bias_in(const double* flat, int l) const {
        return {flat + offsets_[l] + sizes_[l + 1] * sizes_[l], sizes_[l + 1]};
    }

    /// This network as the batched passes (batch_passes.hpp) take it; valid
    /// while the network is alive and its layout unchanged.
    batch::Net batch_net() const {
        return {num_layers(), sizes_.data(), offsets_.data(), params_.data(), hidden_, output_, max_width_,
                activations_size_};
    }

    /// Weights and biases uniform in +-scale/sqrt(fan_in).
    void initialize(Rng& rng, double scale);

    /// Doubles of scratch each method below needs.
    Index forward_scratch(Index n) const { return 2 * max_width_ * n; }
    Index vjp_scratch() const { return activations_size_ + 2 * max_width_; }
    Index jacobian_scratch() const {
        return activations_size_ + max_width_ + 2 * max_width_ * std::max(input_dim(), output_dim());
    }

    /// Y (output x n) = f(X) for X (input x n), batched over columns.
    void forward(ConstMatrixRef X, MatrixRef Y, double* scratch) const;
    /// y = f(x) (if y is non-empty) and out = J(x)^T v: one forward, one backward pass.
    void forward_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out,
                     double* scratch) const;
    /// J (output x input): forward-mode tangents or one backward pass per
    /// output, whichever propagates the narrower matrix.
    void jacobian(ConstVectorRef x, MatrixRef J, double* scratch) const;

private:
    /// Activations a_1..a_L of one input, stored back to back in `acts`.
    void forward_one(ConstVectorRef x, double* acts) const;

    std::vector<Index> sizes_;
    std::vector<Index> offsets_;
    Activation hidden_ = Activation::sigmoid;
    Activation output_ = Activation::linear;
    Vector params_;
    Index max_width_ = 0;
    Index activations_size_ = 0;  // sum of sizes[1..L]
};

/// Grow-only scratch memory of the calling thread (never shrinks, so a thread
/// alternating between models stops allocating once it has seen the largest).
double* thread_scratch(Index doubles);

}  // namespace ebnn::mlp
