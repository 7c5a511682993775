// No heap allocation on the hot paths: prediction, VJP and Jacobian of a
// loaded model, and one gradient step of the learner. Counts this thread's
// calls into malloc with the program's counter (core/testing/hook/heap_counter_hook.cpp,
// compiled into this executable as into `ebnn`; the plugin's calls bind to
// it too).
#include <catch2/catch.hpp>

#include <cstddef>

#include "ebnn/heap_counter.hpp"
#include "mlp_helpers.hpp"
#include "optimizer.hpp"
#include "slope_gradient.hpp"

namespace {

ebnn::HeapAllocations counted() {
    const auto counter = ebnn::heap_allocation_counter();
    REQUIRE(counter != nullptr);
    return counter();
}

long allocations() { return static_cast<long>(counted().calls); }
long bytes() { return static_cast<long>(counted().bytes); }

}  // namespace

using namespace mlp_test;

TEST_CASE("mlp: const methods and gradient steps do not allocate") {
    auto model = make(6, 3, {{"hidden", {7, 5}}, {"epochs", 5}});
    const long before_fit = allocations();
    model->fit(offset_data(6, 3, 20, 2));
    REQUIRE(allocations() > before_fit);  // the counter sees the plugin's allocations

    ebnn::Rng rng(1);
    const Vector x = random_vector(rng, 6, 0.0, 6.0), v = random_vector(rng, 3, -1.0, 1.0);
    Matrix X(6, 16), Y(3, 16), J(3, 6), J2(3, 6);
    for (Index j = 0; j < X.cols(); ++j) X.col(j) = random_vector(rng, 6, 0.0, 6.0);
    Vector y(3), g(6);
    Matrix V(3, 16), G(6, 16), Js(18, 16);
    V.setConstant(0.5);
    auto hot_path = [&] {
        model->predict_batch(X, Y);
        model->vjp_batch(X, V, G);
        model->predict_one(x, y);
        model->vjp(x, v, g);
        model->predict_and_vjp(x, v, y, g);
        model->jacobian(x, J);
        model->jacobian_batch(X, Js);
    };
    hot_path();  // grows this thread's scratch once
    const long start = allocations();
    for (int repeat = 0; repeat < 10; ++repeat) hot_path();
    CHECK(allocations() - start == 0);

    // One learner step: loss and gradient of a batch with slopes, optimizer update.
    ebnn::mlp::Network net({6, 7, 5, 3}, ebnn::mlp::Activation::tanh, ebnn::mlp::Activation::linear);
    net.initialize(rng, 1.0);
    const Index B = 8;
    Matrix Xb(6, B), Yb(3, B), S(18, B);
    Xb.setConstant(0.3);
    Yb.setConstant(0.1);
    S.setConstant(-0.2);
    const Vector alpha = Vector::Constant(5, 0.5);
    ebnn::mlp::GradientWorkspace ws;
    ws.reserve(net, B, true);
    Vector grad = Vector::Zero(net.num_parameters());
    auto opt = ebnn::mlp::make_optimizer({}, net.num_parameters());
    const long start_step = allocations();
    for (int repeat = 0; repeat < 10; ++repeat) {
        grad.setZero();
        ebnn::mlp::batch_loss(net, {Xb, Yb, S.leftCols(5), alpha}, ws, &grad);
        opt->step(net.parameters(), grad);
    }
    CHECK(allocations() - start_step == 0);
}

namespace {

/// n examples with slopes on every other one (so the slope path, the split
/// and the scaling are all exercised).
ebnn::TrainingSet slope_data(Index n, std::uint64_t seed) {
    auto d = offset_data(6, 3, n, seed);
    d.allocate_slopes();
    ebnn::Rng rng(seed + 1);
    for (Index j = 0; j < n; ++j) {
        d.slopes.col(j) = random_vector(rng, 18, -1.0, 1.0);
        d.slope_weights[j] = j % 2 ? 0.5 : 0.0;
    }
    return d;
}

struct Count {
    long calls, bytes;
};

Count allocations_of_fit(ebnn::Approximator& model, const ebnn::TrainingSet& data) {
    const long calls = allocations(), start = bytes();
    model.fit(data);
    return {allocations() - calls, bytes() - start};
}

}  // namespace

TEST_CASE("mlp: repeated fits reuse their buffers") {
    // The fit loop allocates nothing per batch or epoch, and a fit like an
    // earlier one only makes its few fixed-size allocations (index lists,
    // network copies), however many examples, epochs or batches it has.
    for (const nlohmann::json& params : {nlohmann::json{{"hidden", {7, 5}}},
                                         nlohmann::json{{"hidden", {7}}, {"scale_inputs", false},
                                                        {"scale_outputs", false},
                                                        {"validation_fraction", 0.0}}}) {
        CAPTURE(params.dump());
        auto p = params;
        p["epochs"] = 3;
        auto few = make(6, 3, p);
        p["epochs"] = 30;
        auto many = make(6, 3, p);
        p["batch_size"] = 1024;
        auto full = make(6, 3, p);
        const auto small = slope_data(40, 3), large = slope_data(400, 4);
        for (auto* model : {few.get(), many.get(), full.get()}) {
            model->fit(large);  // grows the buffers
            model->fit(small);
        }
        // Fixed-size: far less than one copy of the 400 examples' slopes (58 kB).
        const Count steady = allocations_of_fit(*few, small);
        CAPTURE(steady.calls, steady.bytes);
        CHECK(steady.calls < 60);
        CHECK(steady.bytes < 8000);
        for (const Count c : {allocations_of_fit(*few, large), allocations_of_fit(*many, large),
                              allocations_of_fit(*full, large), allocations_of_fit(*full, small)}) {
            CHECK(c.calls == steady.calls);  // whatever the size, epochs (10x) or batches (one of all)
            CHECK(c.bytes == steady.bytes);
        }
    }
}
