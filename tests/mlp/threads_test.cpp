// Const methods from several threads on one trained model equal the
// single-threaded results, bit for bit.
#include <catch2/catch.hpp>

#include <thread>

#include "mlp_helpers.hpp"

using namespace mlp_test;

TEST_CASE("mlp: concurrent predictions, VJPs and Jacobians equal sequential ones") {
    auto model = make(5, 3, {{"hidden", {9, 6}}, {"epochs", 20}});
    model->fit(offset_data(5, 3, 30, 4));
    ebnn::Rng rng(6);
    const Index n = 64;
    Matrix X(5, n), V(3, n);
    for (Index j = 0; j < n; ++j) {
        X.col(j) = random_vector(rng, 5, -1.0, 7.0);
        V.col(j) = random_vector(rng, 3, -1.0, 1.0);
    }
    struct Results {
        Matrix Y, G, J;
    };
    auto compute = [&](Results& r) {
        r.Y = model->predict_many(X);
        r.G.resize(5, n);
        r.J.resize(3 * 5, n);
        Vector g(5), y(3);
        Matrix J(3, 5);
        for (int repeat = 0; repeat < 20; ++repeat)
            for (Index j = 0; j < n; ++j) {
                model->predict_and_vjp(X.col(j), V.col(j), y, g);
                r.G.col(j) = g;
                model->jacobian(X.col(j), J);
                r.J.col(j) = J.reshaped();
                model->predict_one(X.col(j), y);
                r.Y.col(j) = y;
            }
    };
    Results sequential;
    compute(sequential);
    std::vector<Results> parallel(4);
    std::vector<std::thread> threads;
    for (auto& r : parallel) threads.emplace_back(compute, std::ref(r));
    for (auto& t : threads) t.join();
    for (const auto& r : parallel) {
        CHECK((r.Y.array() == sequential.Y.array()).all());
        CHECK((r.G.array() == sequential.G.array()).all());
        CHECK((r.J.array() == sequential.J.array()).all());
    }
}
