#include "rbf_network.hpp"

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include <ebnn/binary_io.hpp>
#include <ebnn/error.hpp>
#include <ebnn/random.hpp>

namespace rbf {

using ebnn::ConstMatrixRef;
using ebnn::ConstVectorRef;
using ebnn::Index;
using ebnn::Matrix;
using ebnn::MatrixRef;
using ebnn::Vector;
using ebnn::VectorRef;

namespace {
constexpr std::uint32_t kFormat = 1;
}

RbfNetwork::RbfNetwork(Index input_dim, Index output_dim, Settings settings, std::uint64_t seed)
    : input_dim_(input_dim),
      output_dim_(output_dim),
      settings_(settings),
      seed_(seed),
      inv_two_var_(1.0 / (2.0 * settings.width * settings.width)),
      inv_var_(1.0 / (settings.width * settings.width)),
      centres_(input_dim, 0),
      weights_(output_dim, 0),
      bias_(Vector::Zero(output_dim)) {}

// The per-unit loops below need no scratch memory: nothing is allocated on
// the prediction and derivative paths, and nothing is shared between threads.
double RbfNetwork::unit(Index m, ConstVectorRef x) const {
    return std::exp(-(centres_.col(m) - x).squaredNorm() * inv_two_var_);
}

void RbfNetwork::predict_one(ConstVectorRef x, VectorRef y) const {
    y = bias_;
    for (Index m = 0; m < centres_.cols(); ++m) y += unit(m, x) * weights_.col(m);
}

void RbfNetwork::predict_batch(ConstMatrixRef X, MatrixRef Y) const {
    for (Index c = 0; c < X.cols(); ++c) {
        Y.col(c) = bias_;
        for (Index m = 0; m < centres_.cols(); ++m) Y.col(c) += unit(m, X.col(c)) * weights_.col(m);
    }
}

void RbfNetwork::vjp(ConstVectorRef x, ConstVectorRef v, VectorRef out) const {
    // out = sum_m (v . W_m) phi_m (c_m - x) / sigma^2
    out.setZero();
    for (Index m = 0; m < centres_.cols(); ++m)
        out += (v.dot(weights_.col(m)) * unit(m, x) * inv_var_) * (centres_.col(m) - x);
}

void RbfNetwork::predict_and_vjp(ConstVectorRef x, ConstVectorRef v, VectorRef y, VectorRef out) const {
    y = bias_;
    out.setZero();
    for (Index m = 0; m < centres_.cols(); ++m) {
        const double phi = unit(m, x);
        y += phi * weights_.col(m);
        out += (v.dot(weights_.col(m)) * phi * inv_var_) * (centres_.col(m) - x);
    }
}

void RbfNetwork::jacobian(ConstVectorRef x, MatrixRef J) const {
    J.setZero();
    for (Index m = 0; m < centres_.cols(); ++m) {
        const double s = unit(m, x) * inv_var_;
        for (Index j = 0; j < input_dim_; ++j) J.col(j) += (s * (centres_(j, m) - x[j])) * weights_.col(m);
    }
}

Matrix RbfNetwork::choose_centres(const Matrix& inputs, std::uint64_t seed) const {
    const Index n = inputs.cols();
    const Index M = settings_.centres;
    // A seeded subset of the inputs: the first M of a Fisher-Yates shuffle.
    ebnn::Rng rng(seed);
    std::vector<Index> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), Index{0});
    rng.shuffle(order.begin(), order.end());
    Matrix centres(input_dim_, M);
    for (Index m = 0; m < std::min(M, n); ++m) centres.col(m) = inputs.col(order[static_cast<std::size_t>(m)]);
    // Fewer examples than units: the remaining units sit one width away from
    // an example in a random direction. A unit centred exactly on an example
    // has zero slope there, so without these the slope targets (which carry
    // what few values cannot) would have too few units to act on.
    Vector direction(input_dim_);
    for (Index m = n; m < M; ++m) {
        for (Index j = 0; j < input_dim_; ++j) direction[j] = rng.normal();
        centres.col(m) = inputs.col(order[static_cast<std::size_t>(m % n)]) +
                         settings_.width * direction / std::max(direction.norm(), 1e-12);
    }
    if (settings_.selection != CentreSelection::kmeans) return centres;

    // k-means-lite: Lloyd iterations; a unit that wins no input stays put.
    Matrix sums(input_dim_, M);
    Vector counts(M);
    for (int it = 0; it < settings_.kmeans_iterations; ++it) {
        sums.setZero();
        counts.setZero();
        for (Index i = 0; i < n; ++i) {
            Index best = 0;
            (centres.colwise() - inputs.col(i)).colwise().squaredNorm().minCoeff(&best);
            sums.col(best) += inputs.col(i);
            counts[best] += 1.0;
        }
        for (Index m = 0; m < M; ++m)
            if (counts[m] > 0) centres.col(m) = sums.col(m) / counts[m];
    }
    return centres;
}

ebnn::FitReport RbfNetwork::fit(const ebnn::TrainingSet& data) {
    data.validate(input_dim_, output_dim_, "rbf: training set");
    const Index n = data.size();
    if (n == 0) throw ebnn::DimensionError("rbf: cannot fit an empty training set");

    // Everything is computed into locals and committed at the end: a fit
    // that throws leaves the network as it was.
    const Matrix centres = choose_centres(data.inputs, ebnn::derive_seed(seed_, "centres/" + std::to_string(fits_)));
    const Index M = centres.cols(), P = M + 1;  // unknowns per output: W row + bias
    auto phi_of = [&](ConstVectorRef x, VectorRef phi) {
        for (Index m = 0; m < M; ++m) phi[m] = std::exp(-(centres.col(m) - x).squaredNorm() * inv_two_var_);
    };

    // Normal equations  G [W b]^T = R  of
    //   (1/n) sum_i |W phi_i + b - y_i|^2 + alpha_i |W D_i - S_i|_F^2  +  ridge |W|^2.
    Matrix G = Matrix::Zero(P, P);
    Matrix R = Matrix::Zero(P, output_dim_);
    Vector psi(P), phi(M);
    Matrix D(M, input_dim_);
    for (Index i = 0; i < n; ++i) {
        const auto x = data.inputs.col(i);
        phi_of(x, phi);
        psi.head(M) = phi;
        psi[M] = 1.0;
        G.selfadjointView<Eigen::Lower>().rankUpdate(psi);
        R.noalias() += psi * data.targets.col(i).transpose();
        const double alpha = data.has_slopes() ? data.slope_weights[i] : 0.0;
        if (alpha > 0.0) {
            for (Index j = 0; j < input_dim_; ++j)
                D.col(j) = (phi.array() * (centres.row(j).transpose().array() - x[j]) * inv_var_).matrix();
            G.topLeftCorner(M, M).selfadjointView<Eigen::Lower>().rankUpdate(D, alpha);
            R.topRows(M).noalias() += alpha * D * data.slope(i).transpose();
        }
    }
    G /= static_cast<double>(n);
    R /= static_cast<double>(n);
    G.diagonal().head(M).array() += settings_.ridge;
    const Eigen::LDLT<Matrix, Eigen::Lower> solver(G);
    const Matrix theta = solver.solve(R);  // P x output_dim
    if (solver.info() != Eigen::Success || !theta.allFinite())
        throw ebnn::NumericalError("rbf: the normal equations are singular; raise \"ridge\" or \"width\"");

    centres_ = centres;
    weights_ = theta.topRows(M).transpose();
    bias_ = theta.row(M).transpose();
    ++fits_;

    ebnn::FitReport report;
    report.epochs = 1;
    Vector y(output_dim_);
    Matrix J(output_dim_, input_dim_);
    for (Index i = 0; i < n; ++i) {
        predict_one(data.inputs.col(i), y);
        report.value_loss += (y - data.targets.col(i)).squaredNorm();
        if (data.has_slopes() && data.slope_weights[i] > 0.0) {
            jacobian(data.inputs.col(i), J);
            report.slope_loss += data.slope_weights[i] * (J - data.slope(i)).squaredNorm();
        }
    }
    report.value_loss /= static_cast<double>(n);
    report.slope_loss /= static_cast<double>(n);
    report.validation_loss = std::nan("");
    if (!std::isfinite(report.value_loss) || !std::isfinite(report.slope_loss))
        throw ebnn::NumericalError("rbf: the fitted network predicts NaN or infinity");
    return report;
}

void RbfNetwork::save(std::ostream& out) const {
    ebnn::binary::write<std::uint32_t>(out, kFormat);
    ebnn::binary::write<std::uint64_t>(out, fits_);
    ebnn::binary::write_matrix(out, centres_);
    ebnn::binary::write_matrix(out, weights_);
    ebnn::binary::write_matrix(out, bias_);
}

void RbfNetwork::load(std::istream& in) {
    // Read and check everything first; assign only when all of it is good.
    const auto format = ebnn::binary::read<std::uint32_t>(in);
    if (format != kFormat)
        throw ebnn::ModelFileError("rbf: payload format " + std::to_string(format) + ", expected " +
                                   std::to_string(kFormat));
    const auto fits = ebnn::binary::read<std::uint64_t>(in);
    Matrix centres = ebnn::binary::read_matrix(in);
    Matrix weights = ebnn::binary::read_matrix(in);
    Matrix bias = ebnn::binary::read_matrix(in);
    ebnn::binary::expect_end(in);
    if (centres.rows() != input_dim_ || weights.rows() != output_dim_ || weights.cols() != centres.cols() ||
        bias.rows() != output_dim_ || bias.cols() != 1)
        throw ebnn::ModelFileError("rbf: payload shapes do not fit a " + std::to_string(input_dim_) + "->" +
                                   std::to_string(output_dim_) + " network");
    if (!centres.allFinite() || !weights.allFinite() || !bias.allFinite())
        throw ebnn::ModelFileError("rbf: payload contains NaN or infinity");
    centres_ = std::move(centres);
    weights_ = std::move(weights);
    bias_ = bias.col(0);
    fits_ = fits;
}

}  // namespace rbf
