#include "network.hpp"

#include <cmath>
#include <utility>

#include "activation.hpp"
#include "ebnn/error.hpp"

namespace ebnn::mlp {

using MapM = Eigen::Map<Matrix>;
using MapV = Eigen::Map<Vector>;
using CMapV = Eigen::Map<const Vector>;

Activation parse_activation(const std::string& name) {
    if (name == "linear") return Activation::linear;
    if (name == "sigmoid") return Activation::sigmoid;
    if (name == "tanh") return Activation::tanh;
    throw ConfigError("unknown activation '" + name + "' (expected linear, sigmoid or tanh)");
}

const char* to_string(Activation a) {
    switch (a) {
        case Activation::linear: return "linear";
        case Activation::sigmoid: return "sigmoid";
        case Activation::tanh: return "tanh";
    }
    return "?";
}

Network::Network(std::vector<Index> sizes, Activation hidden, Activation output)
    : sizes_(std::move(sizes)), hidden_(hidden), output_(output) {
    if (sizes_.size() < 2) throw ConfigError("a network needs an input and an output layer");
    Index total = 0;
    for (std::size_t l = 0; l < sizes_.size(); ++l) {
        if (sizes_[l] <= 0) throw ConfigError("layer sizes must be positive");
        max_width_ = std::max(max_width_, sizes_[l]);
        if (l > 0) activations_size_ += sizes_[l];
        if (l + 1 < sizes_.size()) {
            offsets_.push_back(total);
            total += sizes_[l + 1] * (sizes_[l] + 1);
        }
    }
    params_ = Vector::Zero(total);
}

void Network::initialize(Rng& rng, double scale) {
    for (int l = 0; l < num_layers(); ++l) {
        const double bound = scale / std::sqrt(static_cast<double>(sizes_[l]));
        const Index begin = offsets_[l];
        const Index end = begin + sizes_[l + 1] * (sizes_[l] + 1);
        for (Index k = begin; k < end; ++k) params_[k] = rng.uniform(-bound, bound);
    }
}

void Network::forward(ConstMatrixRef X, MatrixRef Y, double* scratch) const {
    const Index n = X.cols();
    const int L = num_layers();
    auto layer = [&](int l, const auto& src, auto&& dst) {
        dst.noalias() = weight(l) * src;
        dst.colwise() += bias(l);
        activate(activation(l), dst);
    };
    if (L == 1) {
        layer(0, X, Y);
        return;
    }
    double* buf[2] = {scratch, scratch + max_width_ * n};
    layer(0, X, MapM(buf[0], sizes_[1], n));
    for (int l = 1; l < L; ++l) {
        const Eigen::Map<const Matrix> src(buf[(l - 1) % 2], sizes_[l], n);
        if (l + 1 == L)
            layer(l, src, Y);
        else
            layer(l, src, MapM(buf[l % 2], sizes_[l + 1], n));
    }
}

void Network::forward_one(ConstVectorRef x, double* acts) const {
    MapV a0(acts, sizes_[1]);
    a0.noalias() = weight(0) * x;
    a0 += bias(0);
    activate(activation(0), a0);
    for (int l = 1; l < num_layers(); ++l) {
        const CMapV prev(acts, sizes_[l]);
        MapV a(acts + sizes_[l], sizes_[l + 1]);
        a.noalias() = weight(l) * prev;
        a += bias(l);
        activate(activation(l), a);
        acts += sizes_[l];
    }
}

void Network::forward_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out,
                          double* scratch) const {
    const int L = num_layers();
    double* acts = scratch;
    forward_one(x, acts);
    // a_{l+1} starts at act_offset[l]; walk back from the output.
    Index offset = activations_size_ - output_dim();
    if (y.size() > 0) y = CMapV(acts + offset, output_dim());
    double* buf[2] = {scratch + activations_size_, scratch + activations_size_ + max_width_};
    MapV g(buf[0], output_dim());
    g = v;
    int cur = 0;
    for (int l = L - 1; l >= 0; --l) {
        const CMapV a(acts + offset, sizes_[l + 1]);
        MapV gz(buf[cur], sizes_[l + 1]);
        scale_by_derivative(activation(l), a, gz);  // gz <- act'(z) * g
        if (l == 0) {
            out.noalias() = weight(0).transpose() * gz;
        } else {
            MapV next(buf[1 - cur], sizes_[l]);
            next.noalias() = weight(l).transpose() * gz;
            cur = 1 - cur;
            offset -= sizes_[l];
        }
    }
}

void Network::jacobian(ConstVectorRef x, MatrixRef J, double* scratch) const {
    const int L = num_layers();
    double* acts = scratch;
    forward_one(x, acts);
    MapV d(scratch + activations_size_, max_width_);
    double* base = scratch + activations_size_ + max_width_;
    const Index in = input_dim(), out = output_dim();
    // Start offsets of a_{l+1} inside acts.
    auto act_offset = [&](int l) {
        Index o = 0;
        for (int k = 1; k <= l; ++k) o += sizes_[k];
        return o;
    };
    if (out < in) {
        // Reverse mode: G = (dy/dz_{l+1})^T, h_{l+1} x out, from the output down.
        const Index width = out;
        double* buf[2] = {base, base + max_width_ * width};
        int cur = 0;
        MapM G(buf[cur], out, out);
        G.setZero();
        {
            const CMapV a(acts + act_offset(L - 1), out);
            auto dl = d.head(out);
            derivative_into(activation(L - 1), a, dl);
            G.diagonal() = dl;
        }
        for (int l = L - 1; l >= 1; --l) {
            const Eigen::Map<const Matrix> Gc(buf[cur], sizes_[l + 1], width);
            MapM Gn(buf[1 - cur], sizes_[l], width);
            Gn.noalias() = weight(l).transpose() * Gc;
            const CMapV a(acts + act_offset(l - 1), sizes_[l]);
            auto dl = d.head(sizes_[l]);
            derivative_into(activation(l - 1), a, dl);
            Gn.array().colwise() *= dl.array();
            cur = 1 - cur;
        }
        const Eigen::Map<const Matrix> G1(buf[cur], sizes_[1], width);
        J.noalias() = G1.transpose() * weight(0);
        return;
    }
    // Forward mode: T = da_{l+1}/dx, h_{l+1} x in, from the input up.
    double* buf[2] = {base, base + max_width_ * in};
    int cur = 0;
    for (int l = 0; l < L; ++l) {
        const CMapV a(acts + act_offset(l), sizes_[l + 1]);
        auto dl = d.head(sizes_[l + 1]);
        derivative_into(activation(l), a, dl);
        auto step = [&](auto&& T) {
            if (l == 0)
                T = weight(0);
            else
                T.noalias() = weight(l) * Eigen::Map<const Matrix>(buf[cur], sizes_[l], in);
            T.array().colwise() *= dl.array();
        };
        if (l + 1 == L) {
            step(J);
        } else {
            step(MapM(buf[1 - cur], sizes_[l + 1], in));
            cur = 1 - cur;
        }
    }
}

double* thread_scratch(Index doubles) {
    thread_local std::vector<double> buffer;
    if (static_cast<Index>(buffer.size()) < doubles) buffer.resize(static_cast<std::size_t>(doubles));
    return buffer.data();
}

}  // namespace ebnn::mlp
