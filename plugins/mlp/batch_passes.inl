// The passes of batch_passes.hpp, compiled once per target: the including
// file names its copy's namespace in EBNN_MLP_BATCH_TARGET. Include only
// Eigen and Eigen-free headers here (see batch_passes.hpp).
#include <Eigen/Core>

#include "batch_passes.hpp"

namespace ebnn::mlp::batch::EBNN_MLP_BATCH_TARGET {
namespace {

using Index = std::ptrdiff_t;
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;
using MapM = Eigen::Map<Matrix>;
using CMapM = Eigen::Map<const Matrix>;
using Strided = Eigen::Map<Matrix, 0, Eigen::OuterStride<>>;
using CStrided = Eigen::Map<const Matrix, 0, Eigen::OuterStride<>>;

CMapM weight(const Net& net, int l) { return {net.params + net.offsets[l], net.sizes[l + 1], net.sizes[l]}; }

Eigen::Map<const Eigen::VectorXd> bias(const Net& net, int l) {
    return {net.params + net.offsets[l] + net.sizes[l + 1] * net.sizes[l], net.sizes[l + 1]};
}

Activation activation(const Net& net, int l) { return l + 1 == net.layers ? net.output : net.hidden; }

CStrided view(In m) { return {m.data, m.rows, m.cols, Eigen::OuterStride<>(m.stride)}; }
Strided view(Out m) { return {m.data, m.rows, m.cols, Eigen::OuterStride<>(m.stride)}; }

// The activations and act' of activation.hpp, which this file may not
// include (through network.hpp it names the plugin's Eigen types).
void activate(Activation f, MapM z) {
    switch (f) {
        case Activation::sigmoid: z.array() = 1.0 / (1.0 + (-z.array()).exp()); break;
        case Activation::tanh: z.array() = z.array().tanh(); break;
        case Activation::linear: break;
    }
}

/// g <- act'(z) . g, with act' from a = act(z).
template <class G>
void scale_by_derivative(Activation f, const CMapM& a, G&& g) {
    switch (f) {
        case Activation::sigmoid: g.array() *= a.array() * (1.0 - a.array()); break;
        case Activation::tanh: g.array() *= 1.0 - a.array().square(); break;
        case Activation::linear: break;
    }
}

/// The scratch of one call: every layer's values A_{l+1} (sizes[l+1] x n)
/// back to back, then three max_width x n buffers.
struct Scratch {
    Scratch(const Net& net, Index n, double* base)
        : net(net), n(n), acts(base), buf{base + net.activations_size * n,
                                          base + (net.activations_size + net.max_width) * n,
                                          base + (net.activations_size + 2 * net.max_width) * n} {}
    CMapM values(int l) const {
        Index offset = 0;
        for (int k = 0; k < l; ++k) offset += net.sizes[k + 1] * n;
        return {acts + offset, net.sizes[l + 1], n};
    }
    const Net& net;
    Index n;
    double* acts;
    double* buf[3];
};

/// The forward pass, keeping the values. A linear output layer's are not
/// needed (its act' is 1); returns how many layers were kept.
int forward(const Scratch& s, In X) {
    const Net& net = s.net;
    const int kept = net.output == Activation::linear ? net.layers - 1 : net.layers;
    double* a = s.acts;
    for (int l = 0; l < kept; ++l) {
        MapM A(a, net.sizes[l + 1], s.n);
        if (l == 0)
            A.noalias() = weight(net, 0) * view(X);
        else
            A.noalias() = weight(net, l) * CMapM(a - net.sizes[l] * s.n, net.sizes[l], s.n);
        A.colwise() += bias(net, l);
        activate(activation(net, l), A);
        a += net.sizes[l + 1] * s.n;
    }
    return kept;
}

/// dst = the input's cotangents, from the output's in buf[0] (output x n),
/// through buf[0] and buf[1].
template <class Dst>
void backward(const Scratch& s, int kept, Dst&& dst) {
    const Net& net = s.net;
    int cur = 0;
    for (int l = net.layers - 1; l >= 0; --l) {
        MapM G(s.buf[cur], net.sizes[l + 1], s.n);
        if (l < kept) scale_by_derivative(activation(net, l), s.values(l), G);
        if (l == 0) {
            dst.noalias() = weight(net, 0).transpose() * G;
        } else {
            MapM next(s.buf[1 - cur], net.sizes[l], s.n);
            if (net.sizes[l + 1] == 1)  // one unit (a Q net's output): an outer product, not a GEMM of depth 1
                next.noalias() = weight(net, l).row(0).transpose() * G.row(0);
            else
                next.noalias() = weight(net, l).transpose() * G;
            cur = 1 - cur;
        }
    }
}

}  // namespace

void vjp(const Net& net, In X, In V, Out out, double* scratch) {
    const Scratch s(net, X.cols, scratch);
    const int kept = forward(s, X);
    MapM(s.buf[0], V.rows, s.n) = view(V);
    backward(s, kept, view(out));
}

void jacobian(const Net& net, In X, Out out, double* scratch) {
    const Scratch s(net, X.cols, scratch);
    const Index in = net.sizes[0], outputs = net.sizes[net.layers];
    const int kept = forward(s, X);
    if (outputs < in) {
        // Row k of every J_i: the backward pass of the unit cotangent e_k.
        // Its entries sit every outputs-th row of out, so a wider net's pass
        // goes through buf[2] (a product into strided rows would allocate).
        for (Index k = 0; k < outputs; ++k) {
            MapM G(s.buf[0], outputs, s.n);
            G.setZero();
            G.row(k).setOnes();
            if (outputs == 1) {
                backward(s, kept, view(out));
                continue;
            }
            MapM row(s.buf[2], in, s.n);
            backward(s, kept, row);
            for (Index i = 0; i < s.n; ++i)
                for (Index j = 0; j < in; ++j) out.data[i * out.stride + j * outputs + k] = row(j, i);
        }
        return;
    }
    // Column j of every J_i: the tangent of input j pushed forward, which
    // fills rows j * outputs .. (j + 1) * outputs - 1 of out.
    for (Index j = 0; j < in; ++j) {
        int cur = 0;
        for (int l = 0; l < net.layers; ++l) {
            auto step = [&](auto&& T) {
                if (l == 0)
                    T.colwise() = weight(net, 0).col(j);
                else
                    T.noalias() = weight(net, l) * CMapM(s.buf[cur], net.sizes[l], s.n);
                if (l < kept) scale_by_derivative(activation(net, l), s.values(l), T);
            };
            if (l + 1 == net.layers) {
                step(Strided(out.data + j * outputs, outputs, s.n, Eigen::OuterStride<>(out.stride)));
            } else {
                step(MapM(s.buf[1 - cur], net.sizes[l + 1], s.n));
                cur = 1 - cur;
            }
        }
    }
}

}  // namespace ebnn::mlp::batch::EBNN_MLP_BATCH_TARGET
