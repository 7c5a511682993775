// The fit loop's internals: early stopping restores the best epoch's weights;
// both optimizers descend.
#include <catch2/catch.hpp>

#include <numeric>

#include "mlp_helpers.hpp"
#include "trainer.hpp"

using namespace mlp_test;
using ebnn::mlp::Activation;
using ebnn::mlp::Network;

namespace {

ebnn::mlp::ScaledData noisy_sine(Index n, std::uint64_t seed) {
    ebnn::Rng rng(seed);
    ebnn::mlp::ScaledData d;
    d.X.resize(1, n);
    d.Y.resize(1, n);
    for (Index j = 0; j < n; ++j) {
        d.X(0, j) = rng.uniform(-1.5, 1.5);
        d.Y(0, j) = std::sin(2.0 * d.X(0, j)) + rng.uniform(-0.4, 0.4);
    }
    return d;
}

}  // namespace

TEST_CASE("mlp trainer: early stopping restores the weights of the best epoch") {
    const auto d = noisy_sine(40, 3);
    std::vector<Index> idx(40);
    std::iota(idx.begin(), idx.end(), Index{0});
    const std::vector<Index> validation(idx.begin(), idx.begin() + 10), train(idx.begin() + 10, idx.end());
    Network net({1, 20, 1}, Activation::tanh, Activation::linear);
    ebnn::Rng init(1), shuffle(2);
    net.initialize(init, 2.0);
    ebnn::mlp::TrainOptions options;
    options.optimizer.learning_rate = 0.05;
    options.epochs = 3000;
    options.patience = 25;
    const auto report = ebnn::mlp::train(net, d, train, validation, options, shuffle);
    REQUIRE(report.early_stopped);
    const auto v = ebnn::mlp::mean_losses(net, d, validation);
    CHECK(v.value + v.slope == report.validation_loss);  // the restored weights are the best ones
    const auto t = ebnn::mlp::mean_losses(net, d, train);
    CHECK(t.value == report.value_loss);
}

TEST_CASE("mlp trainer: SGD with momentum and Adam both fit a smooth function") {
    const auto d = noisy_sine(30, 4);
    std::vector<Index> all(30);
    std::iota(all.begin(), all.end(), Index{0});
    for (auto kind : {ebnn::mlp::OptimizerOptions::Kind::sgd, ebnn::mlp::OptimizerOptions::Kind::adam}) {
        Network net({1, 10, 1}, Activation::sigmoid, Activation::linear);
        ebnn::Rng init(5), shuffle(6);
        net.initialize(init, 2.0);
        const double before = ebnn::mlp::mean_losses(net, d, all).value;
        ebnn::mlp::TrainOptions options;
        options.optimizer.kind = kind;
        options.optimizer.learning_rate = kind == ebnn::mlp::OptimizerOptions::Kind::sgd ? 0.05 : 0.02;
        options.epochs = 300;
        options.batch_size = 10;
        const auto report = ebnn::mlp::train(net, d, all, {}, options, shuffle);
        CAPTURE(static_cast<int>(kind), before, report.value_loss);
        CHECK(std::isnan(report.validation_loss));
        CHECK(report.value_loss < 0.3 * before);
        CHECK(report.value_loss < 0.15);  // noise variance is 0.053
    }
}

TEST_CASE("mlp trainer: skipping the final losses leaves the training itself unchanged") {
    const auto d = noisy_sine(40, 5);
    std::vector<Index> idx(40);
    std::iota(idx.begin(), idx.end(), Index{0});
    const std::vector<Index> validation(idx.begin(), idx.begin() + 10), train(idx.begin() + 10, idx.end());
    ebnn::mlp::TrainOptions options;
    options.epochs = 60;
    options.patience = 10;
    Network a({1, 6, 1}, Activation::sigmoid, Activation::linear);
    ebnn::Rng init(4);
    a.initialize(init, 2.0);
    Network b = a;
    ebnn::Rng shuffle_a(9), shuffle_b(9);
    ebnn::mlp::TrainScratch scratch_a, scratch_b;
    const auto with = ebnn::mlp::train(a, d, train, validation, options, shuffle_a, scratch_a);
    const auto without = ebnn::mlp::train(b, d, train, validation, options, shuffle_b, scratch_b,
                                          ebnn::mlp::FinalLosses::skip);
    CHECK(a.parameters() == b.parameters());
    CHECK(with.epochs == without.epochs);
    CHECK(with.early_stopped == without.early_stopped);
    CHECK(with.validation_loss == without.validation_loss);
    CHECK(with.value_loss > 0.0);
    CHECK(without.value_loss == 0.0);  // not evaluated
    CHECK(without.slope_loss == 0.0);
}
