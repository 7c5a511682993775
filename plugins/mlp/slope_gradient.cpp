#include "slope_gradient.hpp"

#include "activation.hpp"
#include "ebnn/error.hpp"

namespace ebnn::mlp {

void GradientWorkspace::reserve(const Network& net, Index capacity, bool with_slopes) {
    const int L = net.num_layers();
    const Index w = net.max_width(), in = net.input_dim();
    capacity_ = capacity;
    with_slopes_ = with_slopes;
    act_.resize(L);
    d1_.resize(L);
    for (int l = 0; l < L; ++l) {
        act_[l].resize(net.sizes()[l + 1], capacity);
        d1_[l].resize(net.sizes()[l + 1], capacity);
    }
    for (auto& d : delta_) d.resize(w, capacity);
    const Index tangent_cols = with_slopes ? in * capacity : 0;
    zdot_.resize(L);
    adot_.resize(L);
    for (int l = 0; l < L; ++l) {
        zdot_[l].resize(net.sizes()[l + 1], tangent_cols);
        adot_[l].resize(net.sizes()[l + 1], tangent_cols);
    }
    for (auto& g : gbar_) g.resize(w, tangent_cols);
    rowsum_.resize(w);
}

Losses batch_loss(const Network& net, const Batch& batch, GradientWorkspace& ws, Vector* grad) {
    const int L = net.num_layers();
    const Index B = batch.X.cols();
    const Index m = batch.S.cols();
    const Index in = net.input_dim(), out = net.output_dim();
    const Index mi = in * m;
    const auto& sizes = net.sizes();
    if (B > ws.capacity() || (m > 0 && !ws.with_slopes()) || m > B || batch.alpha.size() != m)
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

    // Input tangents of the slope examples, one in-column block per example.
    for (int l = 0; l < L && m > 0; ++l) {
        auto zd = ws.zdot_[l].leftCols(mi);
        auto ad = ws.adot_[l].leftCols(mi);
        if (l == 0)
            for (Index i = 0; i < m; ++i) zd.middleCols(i * in, in) = net.weight(0);
        else
            zd.noalias() = net.weight(l) * ws.adot_[l - 1].leftCols(mi);
        for (Index i = 0; i < m; ++i)
            ad.middleCols(i * in, in) =
                (zd.middleCols(i * in, in).array().colwise() * ws.d1_[l].col(i).array()).matrix();
    }

    // Residuals; their gradients seed the two backward passes.
    auto dA = ws.delta_[0].topRows(out).leftCols(B);
    dA = ws.act_[L - 1].leftCols(B) - batch.Y;
    losses.value = dA.squaredNorm();
    dA *= 2.0;
    auto G = ws.gbar_[0].topRows(out).leftCols(mi);
    for (Index i = 0; i < m; ++i) {
        const Eigen::Map<const Matrix> S(batch.S.col(i).data(), out, in);
        auto Gi = G.middleCols(i * in, in);
        Gi = ws.adot_[L - 1].middleCols(i * in, in) - S;
        losses.slope += batch.alpha[i] * Gi.squaredNorm();
        Gi *= 2.0 * batch.alpha[i];
    }
    if (!grad) return losses;

    int dc = 0, gc = 0;
    for (int l = L - 1; l >= 0; --l) {
        const Index h = sizes[l + 1];
        const Activation f = net.activation(l);
        auto gW = net.weight_in(grad->data(), l);
        auto gb = net.bias_in(grad->data(), l);
        auto dz = ws.delta_[dc].topRows(h).leftCols(B);
        dz.array() *= ws.d1_[l].leftCols(B).array();
        if (m > 0) {
            auto Gl = ws.gbar_[gc].topRows(h).leftCols(mi);
            if (f != Activation::linear) {
                // dLoss/d act'(z) = rowsum(Gbar . Zd), entering dz through act''.
                auto r = ws.rowsum_.head(h);
                for (Index i = 0; i < m; ++i) {
                    r = (Gl.middleCols(i * in, in).array() *
                         ws.zdot_[l].middleCols(i * in, in).array())
                            .rowwise()
                            .sum()
                            .matrix();
                    for (Index k = 0; k < h; ++k)
                        dz(k, i) += second_derivative(f, ws.act_[l](k, i), ws.d1_[l](k, i)) * r[k];
                }
                for (Index i = 0; i < m; ++i)
                    Gl.middleCols(i * in, in).array().colwise() *= ws.d1_[l].col(i).array();
            }
            if (l == 0) {
                for (Index i = 0; i < m; ++i) gW += Gl.middleCols(i * in, in);
            } else {
                gW.noalias() += Gl * ws.adot_[l - 1].leftCols(mi).transpose();
                auto Gn = ws.gbar_[1 - gc].topRows(sizes[l]).leftCols(mi);
                Gn.noalias() = net.weight(l).transpose() * Gl;
                gc = 1 - gc;
            }
        }
        if (l == 0)
            gW.noalias() += dz * batch.X.transpose();
        else
            gW.noalias() += dz * ws.act_[l - 1].leftCols(B).transpose();
        gb += dz.rowwise().sum();
        if (l > 0) {
            auto dn = ws.delta_[1 - dc].topRows(sizes[l]).leftCols(B);
            dn.noalias() = net.weight(l).transpose() * dz;
            dc = 1 - dc;
        }
    }
    return losses;
}

}  // namespace ebnn::mlp
