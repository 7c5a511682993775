// The batched derivatives: jacobian_batch through the plugin against finite
// differences and the per-example jacobian, and both compiled copies of the
// passes (batch_passes.hpp: the baseline's and, where the CPU has it, the
// AVX2 one) against the per-example passes of the same network.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

#include "batch_passes.hpp"
#include "ebnn/error.hpp"
#include "ebnn/finite_difference.hpp"
#include "mlp_helpers.hpp"
#include "network.hpp"

using namespace mlp_test;

namespace {

constexpr double kPassEps = std::numeric_limits<double>::epsilon();

/// max_j |A.col(j) - B.col(j)| / max |B.col(j)|: the batched columns' error
/// in units of each reference column's largest entry.
double worst_column_error(const Matrix& A, const Matrix& B) {
    double worst = 0.0;
    for (Index j = 0; j < A.cols(); ++j) {
        const double scale = std::max(B.col(j).cwiseAbs().maxCoeff(), 1e-300);
        worst = std::max(worst, (A.col(j) - B.col(j)).cwiseAbs().maxCoeff() / scale);
    }
    return worst;
}

Matrix random_inputs(ebnn::Rng& rng, Index rows, Index cols, double lo, double hi) {
    Matrix M(rows, cols);
    for (Index j = 0; j < cols; ++j) M.col(j) = random_vector(rng, rows, lo, hi);
    return M;
}

struct PassArch {
    Index in, out;
    std::vector<Index> hidden;
};

// One output, fewer outputs than inputs, more, as many; two hidden layers and
// none, in each mode of jacobian (reverse: fewer outputs than inputs).
const std::vector<PassArch> kPassArchs = {{4, 1, {8}},    {46, 1, {8}},    {9, 3, {7}}, {4, 5, {10}},
                                          {3, 3, {6, 4}}, {6, 2, {5, 4}}, {2, 4, {}},  {5, 2, {}},
                                          {46, 47, {15}}};

}  // namespace

TEST_CASE("mlp: jacobian_batch matches finite differences and, up to rounding, the per-example jacobian") {
    // Batch sizes around the plugin's chunk of 256 columns, and an empty batch.
    for (const Index n : {Index{0}, Index{1}, Index{7}, Index{300}})
        for (const auto& arch : kPassArchs)
            for (const char* hidden : {"sigmoid", "tanh"})
                for (const char* output : {"linear", "sigmoid"}) {
                    CAPTURE(n, arch.in, arch.out, arch.hidden.size(), hidden, output);
                    auto model = make(arch.in, arch.out,
                                      {{"hidden", arch.hidden}, {"hidden_activation", hidden},
                                       {"output_activation", output}, {"init_scale", 2.0}, {"epochs", 3},
                                       {"validation_fraction", 0.0}});
                    model->fit(offset_data(arch.in, arch.out, 12, 3));  // scaling on
                    CHECK_FALSE(model->jacobian_batch_exact());
                    ebnn::Rng rng(19);
                    const Matrix X = random_inputs(rng, arch.in, n, 0.0, 6.0);
                    const Matrix Out = model->jacobian_many(X);
                    REQUIRE(Out.rows() == arch.out * arch.in);
                    REQUIRE(Out.cols() == n);
                    Matrix reference(arch.out * arch.in, n);
                    for (Index j = 0; j < n; ++j) {
                        const Matrix J = model->jacobian_at(X.col(j));
                        reference.col(j) = Eigen::Map<const Vector>(J.data(), J.size());
                        if (j < 2) {  // finite differences are slow: a few columns
                            const Matrix J_fd = ebnn::numerical_jacobian(*model, X.col(j), 1e-6);
                            CHECK(ebnn::relative_error(Eigen::Map<const Matrix>(Out.col(j).data(), arch.out, arch.in),
                                                       J_fd) < 1e-6);
                        }
                    }
                    // Matrix products sum in another order, with fused multiply-adds
                    // where the CPU has them: some ulps of the largest entry.
                    const double ulps = worst_column_error(Out, reference) / kPassEps;
                    CAPTURE(ulps, ebnn::mlp::batch::target());
                    CHECK(ulps <= batched_bound_ulps());
                }
}

TEST_CASE("mlp: jacobian_batch checks its shapes") {
    auto model = make(3, 2, {{"hidden", {4}}});
    Matrix X = Matrix::Zero(3, 5), Out(6, 5);
    CHECK_THROWS_AS(model->jacobian_batch(X, Out.leftCols(4)), ebnn::DimensionError);
    CHECK_THROWS_AS(model->jacobian_batch(X, Out.topRows(5)), ebnn::DimensionError);
    CHECK_THROWS_AS(model->jacobian_many(X.topRows(2)), ebnn::DimensionError);
}

namespace {

using ebnn::mlp::Activation;
using ebnn::mlp::Network;
namespace batch = ebnn::mlp::batch;

Network random_network(const PassArch& arch, Activation hidden, Activation output, ebnn::Rng& rng) {
    std::vector<Index> sizes{arch.in};
    sizes.insert(sizes.end(), arch.hidden.begin(), arch.hidden.end());
    sizes.push_back(arch.out);
    Network net(sizes, hidden, output);
    net.initialize(rng, 2.0);
    return net;
}

/// The per-example passes: VJPs (in x n) and flattened Jacobians (out * in x n).
std::pair<Matrix, Matrix> per_example(const Network& net, const Matrix& X, const Matrix& V) {
    const Index in = net.input_dim(), out = net.output_dim(), n = X.cols();
    Matrix G(in, n), Js(out * in, n), J(out, in);
    Vector g(in);
    std::vector<double> scratch(static_cast<std::size_t>(std::max(net.vjp_scratch(), net.jacobian_scratch())));
    Eigen::Map<Vector> no_value(nullptr, 0);
    for (Index j = 0; j < n; ++j) {
        net.forward_vjp(X.col(j), V.col(j), no_value, g, scratch.data());
        G.col(j) = g;
        net.jacobian(X.col(j), J, scratch.data());
        Js.col(j) = Eigen::Map<const Vector>(J.data(), J.size());
    }
    return {G, Js};
}

struct Copy {
    const char* name;
    double bound_ulps;  ///< of a column's largest entry
    void (*vjp)(const batch::Net&, batch::In, batch::In, batch::Out, double*);
    void (*jacobian)(const batch::Net&, batch::In, batch::Out, double*);
};

}  // namespace

TEST_CASE("mlp: both copies of the batched passes agree with the per-example passes") {
    std::vector<Copy> copies = {{"baseline", kBaselineUlps, batch::baseline::vjp, batch::baseline::jacobian}};
    if (batch::avx2::available()) copies.push_back({"avx2", kAvx2Ulps, batch::avx2::vjp, batch::avx2::jacobian});
    INFO("dispatch runs " << batch::target());
    const Index n = 37;
    for (const auto& copy : copies)
        for (const auto& arch : kPassArchs)
            for (const Activation hidden : {Activation::sigmoid, Activation::tanh})
                for (const Activation output : {Activation::linear, Activation::sigmoid}) {
                    CAPTURE(copy.name, arch.in, arch.out, arch.hidden.size(), static_cast<int>(hidden),
                            static_cast<int>(output));
                    ebnn::Rng rng(23);
                    const Network net = random_network(arch, hidden, output, rng);
                    const Matrix X = random_inputs(rng, arch.in, n, -2.0, 2.0);
                    const Matrix V = random_inputs(rng, arch.out, n, -1.0, 1.0);
                    // Into the middle of taller matrices: the passes must honour
                    // the strides and write nothing outside.
                    const Index flat = arch.out * arch.in;
                    Matrix G = Matrix::Constant(arch.in + 2, n, 7.0), Js = Matrix::Constant(flat + 3, n, 7.0);
                    std::vector<double> scratch(static_cast<std::size_t>(batch::scratch_doubles(net.batch_net(), n)));
                    const batch::In x{X.data(), arch.in, n, X.outerStride()};
                    copy.vjp(net.batch_net(), x, {V.data(), arch.out, n, V.outerStride()},
                             {G.data() + 1, arch.in, n, G.outerStride()}, scratch.data());
                    copy.jacobian(net.batch_net(), x, {Js.data() + 2, flat, n, Js.outerStride()}, scratch.data());
                    CHECK((G.topRows(1).array() == 7.0).all());
                    CHECK((G.bottomRows(1).array() == 7.0).all());
                    CHECK((Js.topRows(2).array() == 7.0).all());
                    CHECK((Js.bottomRows(1).array() == 7.0).all());

                    const auto [g_ref, J_ref] = per_example(net, X, V);
                    const double vjp_ulps = worst_column_error(G.middleRows(1, arch.in), g_ref) / kPassEps;
                    const double jacobian_ulps = worst_column_error(Js.middleRows(2, flat), J_ref) / kPassEps;
                    CAPTURE(vjp_ulps, jacobian_ulps);
                    // Fused multiply-adds round otherwise than the per-example passes do.
                    const double bound = copy.bound_ulps;
                    CHECK(vjp_ulps <= bound);
                    CHECK(jacobian_ulps <= bound);
                }
}
