#pragma once
// The Tangent-Prop objective of one batch and its exact weight gradient.
//
// For each example: value loss ||g(x) - y||^2 and slope loss
// alpha ||dg/dx(x) - S||_F^2. Input tangents are propagated forward with the
// values (Zd_l = W_l Ad_{l-1}, Ad_l = act'(z_l) . Zd_l, Ad_0 = I) and the
// slope loss is back-propagated through them (double backprop); its
// dependence on z_l through act'(z_l) enters the value backprop via act''.
// Only the batch's first m columns (those with slope targets) take the slope
// path, so examples without slopes cost a plain backprop step.
#include "network.hpp"

namespace ebnn::mlp {

struct Batch {
    ConstMatrixRef X;      ///< input x B
    ConstMatrixRef Y;      ///< output x B
    ConstMatrixRef S;      ///< (output * input) x m: column-major slope targets of columns 0..m-1
    ConstVectorRef alpha;  ///< m slope weights
    /// If set: example i < m has slope target S.col(slope_columns[i]) (S may
    /// then be the whole training set's, so batches need not copy slopes).
    const Index* slope_columns = nullptr;
};

struct Losses {
    double value = 0.0;  ///< sum over the batch
    double slope = 0.0;  ///< sum over the batch, alpha-weighted
};

/// Buffers for batches of up to `capacity` examples. Grow-only: reserving
/// again for the same network and no more examples allocates nothing, so a
/// model keeps one workspace across fits. The slope path works on chunks of
/// at most chunk() examples, so its tangent buffers stay small (cache-sized)
/// whatever the batch size.
class GradientWorkspace {
public:
    void reserve(const Network& net, Index capacity, bool with_slopes);
    Index capacity() const { return capacity_; }
    bool with_slopes() const { return with_slopes_; }
    Index chunk() const { return chunk_; }

private:
    friend Losses batch_loss(const Network&, const Batch&, GradientWorkspace&, Vector*);
    std::vector<Index> sizes_;            // the network reserved for
    std::vector<Activation> acts_;
    Index capacity_ = 0;
    bool with_slopes_ = false;
    Index chunk_ = 0;                     // slope examples per tangent pass
    std::vector<Matrix> act_, d1_;        // a_{l+1}, act'(z_{l+1}): h x capacity
    Vector delta_[2];                     // value backprop, max_width * capacity
    std::vector<Matrix> extra_;           // act'' term of the slope loss for dz_{l+1}: h x capacity
    std::vector<Matrix> zdot_, adot_;     // Zd_{l+1}, Ad_{l+1}: h x (input * chunk)
    Vector gbar_[2];                      // slope backprop, max_width * input * chunk
    Matrix rowsum_;                       // max_width x chunk
    Vector ones_;                         // chunk
};

/// Losses of `batch` (B <= ws.capacity(); slopes need ws.with_slopes()). With
/// `grad` (sized like the parameters), adds the gradient of value + slope
/// loss (sums, not means) w.r.t. the parameters into it.
Losses batch_loss(const Network& net, const Batch& batch, GradientWorkspace& ws, Vector* grad);

}  // namespace ebnn::mlp
