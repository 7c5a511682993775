#include "slope_gradient.hpp"

#include <algorithm>

#include "activation.hpp"
#include "ebnn/error.hpp"

namespace ebnn::mlp {
namespace {

// Layouts. A layer's tangents of the m slope examples form one h x (in * m)
// matrix, block i (h x in) belonging to example i. Its "slice" j is the
// h x m matrix of column j of every block (outer stride h * in): operating
// slice by slice treats all examples at once, with contiguous inner loops.
using MapM = Eigen::Map<Matrix>;
using Slice = Eigen::Map<Matrix, 0, Eigen::OuterStride<>>;

Slice slice(double* base, Index h, Index in, Index m, Index j) {
    return {base + h * j, h, m, Eigen::OuterStride<>(h * in)};
}

}  // namespace

namespace {

/// Slope examples per tangent pass: about 256 KiB of tangents per buffer
/// (L2-resident), at least 4 and at most 64 examples.
Index tangent_chunk(const Network& net) {
    Index width = 1;
    for (std::size_t l = 1; l < net.sizes().size(); ++l) width = std::max(width, net.sizes()[l]);
    constexpr Index kDoubles = 32 * 1024;
    return std::clamp<Index>(kDoubles / (width * net.input_dim()), 4, 64);
}

}  // namespace

void GradientWorkspace::reserve(const Network& net, Index capacity, bool with_slopes) {
    const int L = net.num_layers();
    std::vector<Activation> acts(static_cast<std::size_t>(L));
    for (int l = 0; l < L; ++l) acts[static_cast<std::size_t>(l)] = net.activation(l);
    const bool same_net = sizes_ == net.sizes() && acts_ == acts;
    if (same_net && capacity <= capacity_ && (with_slopes_ || !with_slopes)) return;
    if (same_net) {
        capacity = std::max(capacity, capacity_);
        with_slopes = with_slopes || with_slopes_;
    }
    sizes_ = net.sizes();
    acts_ = std::move(acts);
    const Index w = net.max_width(), in = net.input_dim();
    capacity_ = capacity;
    with_slopes_ = with_slopes;
    chunk_ = with_slopes ? std::min(capacity, tangent_chunk(net)) : 0;
    act_.resize(L);
    d1_.resize(L);
    extra_.resize(L);
    for (int l = 0; l < L; ++l) {
        act_[l].resize(net.sizes()[l + 1], capacity);
        d1_[l].resize(net.sizes()[l + 1], capacity);
        const bool curved = with_slopes && net.activation(l) != Activation::linear;
        extra_[l].resize(net.sizes()[l + 1], curved ? capacity : 0);
    }
    for (auto& d : delta_) d.resize(w * capacity);
    const Index tangent_cols = in * chunk_;
    zdot_.resize(L);
    adot_.resize(L);
    for (int l = 0; l < L; ++l) {
        // Zd is kept only where act'' needs it: non-linear layers past the first
        // (Zd_1 = W_1 for every example).
        const bool keep_zdot = l > 0 && net.activation(l) != Activation::linear;
        zdot_[l].resize(net.sizes()[l + 1], keep_zdot ? tangent_cols : 0);
        adot_[l].resize(net.sizes()[l + 1], tangent_cols);
    }
    for (auto& g : gbar_) g.resize(w * tangent_cols);
    rowsum_.resize(w, chunk_);
    ones_ = Vector::Ones(chunk_);
}

Losses batch_loss(const Network& net, const Batch& batch, GradientWorkspace& ws, Vector* grad) {
    const int L = net.num_layers();
    const Index B = batch.X.cols();
    const Index m = batch.alpha.size();
    const Index in = net.input_dim(), out = net.output_dim();
    const auto& sizes = net.sizes();
    if (B > ws.capacity() || (m > 0 && !ws.with_slopes()) || m > B || ws.sizes_ != sizes ||
        (!batch.slope_columns && batch.S.cols() != m) || (m > 0 && batch.S.rows() != in * out))
        throw Error("mlp: batch does not fit its workspace");
    Losses losses;

    // Values, and act' for the backward and tangent passes.
    auto forward_layer = [&](int l, const auto& src) {
        auto a = ws.act_[l].leftCols(B);
        a.noalias() = net.weight(l) * src;
        a.colwise() += net.bias(l);
        activate(net.activation(l), a);
        auto d1 = ws.d1_[l].leftCols(B);
        derivative_into(net.activation(l), a, d1);
    };
    forward_layer(0, batch.X);
    for (int l = 1; l < L; ++l) forward_layer(l, ws.act_[l - 1].leftCols(B));

    // The slope examples, a chunk of c at a time (columns c0 .. c0 + c - 1).
    // Its gradient goes straight into `grad`, except the act'' terms, which
    // join the value backprop below through extra_.
    for (Index c0 = 0; c0 < m; c0 += ws.chunk_) {
        const Index c = std::min(ws.chunk_, m - c0);
        const Index ci = in * c;
        // Input tangents: Ad_1 = act'(z_1) . W_1, then Zd_l = W_l Ad_{l-1}
        // (one product for the chunk), Ad_l = act'(z_l) . Zd_l.
        for (int l = 0; l < L; ++l) {
            const Index h = sizes[l + 1];
            double* ad = ws.adot_[l].data();
            const auto d1 = ws.d1_[l].middleCols(c0, c).array();
            if (l == 0) {
                for (Index j = 0; j < in; ++j)
                    slice(ad, h, in, c, j) = (d1.colwise() * net.weight(0).col(j).array()).matrix();
                continue;
            }
            const bool linear = net.activation(l) == Activation::linear;
            MapM zd(linear ? ad : ws.zdot_[l].data(), h, ci);  // after a linear layer Ad = Zd
            zd.noalias() = net.weight(l) * ws.adot_[l - 1].leftCols(ci);
            if (!linear)
                for (Index j = 0; j < in; ++j)
                    slice(ad, h, in, c, j) = (slice(zd.data(), h, in, c, j).array() * d1).matrix();
        }
        // Block i of the output tangents, flattened, is a column of S's layout.
        MapM G(ws.gbar_[0].data(), out * in, c);
        G = MapM(ws.adot_[L - 1].data(), out * in, c);
        for (Index i = 0; i < c; ++i) {
            const Index e = c0 + i;
            G.col(i) -= batch.S.col(batch.slope_columns ? batch.slope_columns[e] : e);
            losses.slope += batch.alpha[e] * G.col(i).squaredNorm();
            G.col(i) *= 2.0 * batch.alpha[e];
        }
        if (!grad) continue;
        int gc = 0;
        for (int l = L - 1; l >= 0; --l) {
            const Index h = sizes[l + 1];
            const Activation f = net.activation(l);
            auto gW = net.weight_in(grad->data(), l);
            double* g = ws.gbar_[gc].data();  // dLoss/dAd_l, h x (in * c)
            if (f != Activation::linear) {
                // dLoss/d act'(z_l) = R, R_i = rowsum(Gbar_i . Zd_i); it enters
                // dz through act''. Then Gbar <- act'(z_l) . Gbar = dLoss/dZd_l.
                auto R = ws.rowsum_.topLeftCorner(h, c);
                R.setZero();
                const auto d1 = ws.d1_[l].middleCols(c0, c).array();
                for (Index j = 0; j < in; ++j) {
                    auto Gj = slice(g, h, in, c, j);
                    if (l == 0)
                        R.array() += Gj.array().colwise() * net.weight(0).col(j).array();
                    else
                        R.array() += Gj.array() * slice(ws.zdot_[l].data(), h, in, c, j).array();
                    Gj.array() *= d1;
                }
                ws.extra_[l].middleCols(c0, c).setZero();
                add_second_derivative_term(f, ws.act_[l].middleCols(c0, c),
                                           ws.d1_[l].middleCols(c0, c), R,
                                           ws.extra_[l].middleCols(c0, c));
            }
            if (l == 0) {
                // Zd_1 = W_1 for every example: dLoss/dW_1 gains the sum of the blocks.
                Eigen::Map<Vector>(gW.data(), h * in).noalias() +=
                    MapM(g, h * in, c) * ws.ones_.head(c);
            } else {
                const MapM Gl(g, h, ci);
                gW.noalias() += Gl * ws.adot_[l - 1].leftCols(ci).transpose();
                MapM Gn(ws.gbar_[1 - gc].data(), sizes[l], ci);
                Gn.noalias() = net.weight(l).transpose() * Gl;
                gc = 1 - gc;
            }
        }
    }

    // Value residuals seed the ordinary backprop.
    MapM dA(ws.delta_[0].data(), out, B);
    dA = ws.act_[L - 1].leftCols(B) - batch.Y;
    losses.value = dA.squaredNorm();
    if (!grad) return losses;
    dA *= 2.0;

    int dc = 0;
    for (int l = L - 1; l >= 0; --l) {
        const Index h = sizes[l + 1];
        auto gW = net.weight_in(grad->data(), l);
        auto gb = net.bias_in(grad->data(), l);
        MapM dz(ws.delta_[dc].data(), h, B);
        dz.array() *= ws.d1_[l].leftCols(B).array();
        if (m > 0 && net.activation(l) != Activation::linear) dz.leftCols(m) += ws.extra_[l].leftCols(m);
        if (l == 0)
            gW.noalias() += dz * batch.X.transpose();
        else
            gW.noalias() += dz * ws.act_[l - 1].leftCols(B).transpose();
        gb += dz.rowwise().sum();
        if (l > 0) {
            MapM dn(ws.delta_[1 - dc].data(), sizes[l], B);
            dn.noalias() = net.weight(l).transpose() * dz;
            dc = 1 - dc;
        }
    }
    return losses;
}

}  // namespace ebnn::mlp
