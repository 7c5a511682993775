#include "scaler.hpp"

#include <cmath>

#include "ebnn/error.hpp"

namespace ebnn::mlp {

Scaler Scaler::identity(Index input_dim, Index output_dim) {
    return {Vector::Zero(input_dim), Vector::Ones(input_dim), Vector::Zero(output_dim),
            Vector::Ones(output_dim)};
}

namespace {

void standardise(ConstMatrixRef M, Vector& mean, Vector& scale) {
    const auto n = static_cast<double>(M.cols());
    mean = M.rowwise().sum() / n;
    scale = ((M.colwise() - mean).array().square().rowwise().sum() / n).sqrt().matrix();
    for (Index i = 0; i < scale.size(); ++i)
        // Relative guard: a spread at rounding level of the mean is no spread.
        if (!(scale[i] > 1e-12 * std::max(1.0, std::abs(mean[i])))) scale[i] = 1.0;
}

}  // namespace

Scaler Scaler::fit(ConstMatrixRef X, ConstMatrixRef Y, bool inputs, bool outputs) {
    Scaler s = identity(X.rows(), Y.rows());
    if (X.cols() == 0) return s;
    if (inputs) standardise(X, s.x_mean, s.x_scale);
    if (outputs) standardise(Y, s.y_mean, s.y_scale);
    return s;
}

bool Scaler::is_identity() const {
    return (x_mean.array() == 0).all() && (x_scale.array() == 1).all() &&
           (y_mean.array() == 0).all() && (y_scale.array() == 1).all();
}

Network rescale(const Network& net, const Scaler& from, const Scaler& to) {
    Network result = net;
    // Input side: x~_from = (to.scale * x~_to + to.mean - from.mean) / from.scale.
    {
        auto W = result.weight(0);
        auto b = result.bias(0);
        const Vector shift = ((to.x_mean - from.x_mean).array() / from.x_scale.array()).matrix();
        b += W * shift;
        W = W * (to.x_scale.array() / from.x_scale.array()).matrix().asDiagonal();
    }
    // Output side: y~_to = (from.scale * y~_from + from.mean - to.mean) / to.scale.
    const bool same_output = from.y_mean == to.y_mean && from.y_scale == to.y_scale;
    if (!same_output) {
        if (net.output_activation() != Activation::linear)
            throw Error("mlp: output scaling needs a linear output layer");
        const int last = result.num_layers() - 1;
        auto W = result.weight(last);
        auto b = result.bias(last);
        const Vector ratio = (from.y_scale.array() / to.y_scale.array()).matrix();
        W = ratio.asDiagonal() * W;
        b = ((from.y_scale.array() * b.array() + from.y_mean.array() - to.y_mean.array()) /
             to.y_scale.array())
                .matrix();
    }
    return result;
}

}  // namespace ebnn::mlp
