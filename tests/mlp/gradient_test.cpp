// The Tangent-Prop weight gradient (value and slope terms) against central
// finite differences of the batch loss w.r.t. every weight. Uses the
// plugin's internals directly.
#include <catch2/catch.hpp>

#include "ebnn/finite_difference.hpp"
#include "ebnn/random.hpp"
#include "mlp_helpers.hpp"
#include "mlp_model.hpp"
#include "slope_gradient.hpp"

using namespace mlp_test;
using ebnn::mlp::Activation;
using ebnn::mlp::Network;

namespace {

struct Case {
    std::vector<Index> sizes;
    Activation hidden, output;
};

struct Data {
    Matrix X, Y, S;
    Vector alpha;
    ebnn::mlp::Batch batch(Index m) const {
        return {X, Y, S.leftCols(m), alpha.head(m)};
    }
};

Data batch_data(const Network& net, Index B, ebnn::Rng& rng) {
    const Index in = net.input_dim(), out = net.output_dim();
    Data d;
    d.X.resize(in, B);
    d.Y.resize(out, B);
    d.S.resize(in * out, B);
    for (Index j = 0; j < B; ++j) {
        d.X.col(j) = random_vector(rng, in, -1.5, 1.5);
        d.Y.col(j) = random_vector(rng, out, -1.0, 1.0);
        d.S.col(j) = random_vector(rng, in * out, -1.0, 1.0);
    }
    d.alpha = random_vector(rng, B, 0.2, 2.0);
    return d;
}

double total_loss(const Network& net, const ebnn::mlp::Batch& batch, ebnn::mlp::GradientWorkspace& ws) {
    const auto l = ebnn::mlp::batch_loss(net, batch, ws, nullptr);
    return l.value + l.slope;
}

}  // namespace

TEST_CASE("mlp: value and slope weight gradients match finite differences") {
    const std::vector<Case> cases = {
        {{4, 5, 1}, Activation::sigmoid, Activation::linear},
        {{4, 5, 1}, Activation::tanh, Activation::sigmoid},
        {{3, 6, 4, 2}, Activation::sigmoid, Activation::sigmoid},
        {{3, 6, 4, 2}, Activation::tanh, Activation::linear},
        {{3, 2}, Activation::tanh, Activation::linear},
        {{3, 2}, Activation::sigmoid, Activation::sigmoid},
        {{7, 5, 8}, Activation::tanh, Activation::linear},
    };
    for (const auto& c : cases) {
        Network net(c.sizes, c.hidden, c.output);
        ebnn::Rng rng(c.sizes.size() * 100 + c.sizes.front());
        net.initialize(rng, 2.0);
        const Index B = 5;
        const Data data = batch_data(net, B, rng);
        ebnn::mlp::GradientWorkspace ws;
        ws.reserve(net, B, true);
        // m = 0: values only; m = 3: slopes on a part of the batch; m = B: all.
        for (Index m : {Index{0}, Index{3}, B}) {
            CAPTURE(c.sizes, static_cast<int>(c.hidden), static_cast<int>(c.output), m);
            const auto batch = data.batch(m);
            Vector grad = Vector::Zero(net.num_parameters());
            const auto losses = ebnn::mlp::batch_loss(net, batch, ws, &grad);
            CHECK(losses.value > 0);
            CHECK((m == 0 ? losses.slope == 0 : losses.slope > 0));

            Network probe = net;
            const Vector fd = ebnn::numerical_gradient(
                [&](ebnn::ConstVectorRef theta) {
                    probe.parameters() = theta;
                    return total_loss(probe, batch, ws);
                },
                net.parameters(), 1e-6);
            CHECK(ebnn::relative_error(grad, fd) < 1e-6);
            CHECK(fd.norm() > 1e-2);
        }
    }
}

TEST_CASE("mlp: the slope term's gradient alone matches finite differences") {
    // Difference of two batches, with and without slopes, isolates the
    // double-backprop part, including the act'' term.
    Network net({3, 6, 4, 2}, Activation::sigmoid, Activation::sigmoid);
    ebnn::Rng rng(5);
    net.initialize(rng, 3.0);
    const Data data = batch_data(net, 4, rng);
    ebnn::mlp::GradientWorkspace ws;
    ws.reserve(net, 4, true);
    Vector g_all = Vector::Zero(net.num_parameters()), g_values = g_all;
    ebnn::mlp::batch_loss(net, data.batch(4), ws, &g_all);
    ebnn::mlp::batch_loss(net, data.batch(0), ws, &g_values);
    Network probe = net;
    const Vector fd = ebnn::numerical_gradient(
        [&](ebnn::ConstVectorRef theta) {
            probe.parameters() = theta;
            return ebnn::mlp::batch_loss(probe, data.batch(4), ws, nullptr).slope;
        },
        net.parameters(), 1e-6);
    CHECK(ebnn::relative_error(g_all - g_values, fd) < 1e-6);
    CHECK(fd.norm() > 1e-2);
}

TEST_CASE("mlp: fitting non-standard data makes the scaling active") {
    auto spec = mlp_test::spec(4, 2, {}, 3);
    spec.params = registry().resolve_params("mlp", {{"epochs", 2}});
    ebnn::mlp::MlpApproximator model(spec);
    CHECK(model.scaler().is_identity());
    model.fit(offset_data(4, 2, 20, 9));
    CHECK_FALSE(model.scaler().is_identity());
    CHECK(model.scaler().x_mean.cwiseAbs().minCoeff() > 0.5);
    CHECK(model.scaler().y_scale.maxCoeff() < 0.6);
    const Vector x = (Vector(4) << 1.0, 2.0, 3.0, 4.0).finished();
    CHECK(ebnn::relative_error(model.jacobian_at(x), ebnn::numerical_jacobian(model, x, 1e-6)) < 1e-6);
}

TEST_CASE("mlp: batches larger than the tangent chunk sum their examples' gradients") {
    // 100 inputs x 90 units: the slope path runs 4 examples at a time, so a
    // batch of 10 slope examples takes three chunks; slope targets are named
    // by column (slope_columns) in a larger, permuted set.
    Network net({100, 90, 3}, Activation::tanh, Activation::linear);
    ebnn::Rng rng(17);
    net.initialize(rng, 2.0);
    const Index B = 12, m = 10;
    const Data data = batch_data(net, B, rng);
    Matrix S_all = Matrix::Zero(data.S.rows(), 2 * B);  // example i's target in column 2i+1
    std::vector<Index> columns(static_cast<std::size_t>(m));
    for (Index i = 0; i < m; ++i) {
        S_all.col(2 * i + 1) = data.S.col(i);
        columns[static_cast<std::size_t>(i)] = 2 * i + 1;
    }
    const ebnn::mlp::Batch batch{data.X, data.Y, S_all, data.alpha.head(m), columns.data()};
    ebnn::mlp::GradientWorkspace ws;
    ws.reserve(net, B, true);
    REQUIRE(ws.chunk() == 4);
    Vector grad = Vector::Zero(net.num_parameters());
    const auto losses = ebnn::mlp::batch_loss(net, batch, ws, &grad);

    Vector sum = Vector::Zero(net.num_parameters());
    ebnn::mlp::Losses single_sum;
    for (Index j = 0; j < B; ++j) {
        const Index mj = j < m ? 1 : 0;
        const auto l = ebnn::mlp::batch_loss(
            net, {data.X.col(j), data.Y.col(j), data.S.col(j).head(mj * data.S.rows()).reshaped(data.S.rows(), mj),
                  data.alpha.segment(j, mj)},
            ws, &sum);
        single_sum.value += l.value;
        single_sum.slope += l.slope;
    }
    CHECK(losses.value == Approx(single_sum.value).epsilon(1e-12));
    CHECK(losses.slope == Approx(single_sum.slope).epsilon(1e-12));
    CHECK(losses.slope > 0);
    CHECK(ebnn::relative_error(grad, sum) < 1e-12);

    // And the batch gradient is the loss's derivative: central differences
    // along a few random directions (a full finite-difference gradient of
    // 9k weights would be slow).
    Network probe = net;
    for (int k = 0; k < 3; ++k) {
        const Vector dir = random_vector(rng, net.num_parameters(), -1.0, 1.0).normalized();
        const double h = 1e-5;
        probe.parameters() = net.parameters() + h * dir;
        const double up = total_loss(probe, batch, ws);
        probe.parameters() = net.parameters() - h * dir;
        const double down = total_loss(probe, batch, ws);
        CHECK((up - down) / (2 * h) == Approx(grad.dot(dir)).epsilon(1e-6));
    }
}
