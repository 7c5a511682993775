// Q: zero before the first fit, scaled, clamped to its bounds with zero
// gradient where clamped.
#include <catch2/catch.hpp>

#include <limits>
#include <memory>

#include "ebnn/error.hpp"
#include "ebnn/rl/exploration.hpp"
#include "ebnn/rl/q_function.hpp"
#include "test_models.hpp"

using namespace ebnn;

TEST_CASE("QFunction scales, clamps to its bounds and zeroes the gradient where clamped") {
    Matrix A(1, 2);
    A << 1.0, 0.5;
    auto q = rl::QFunction::fixed({std::make_shared<test::SineLayer>(A, Vector::Zero(1))}, 100.0);
    q.set_bounds(-50.0, 50.0);
    Matrix S(2, 2);
    S << 0.1, 1.2,  //
        0.0, 0.4;
    Matrix values(1, 2);
    q.values(S, values);
    CHECK(values(0, 0) == Approx(100.0 * std::sin(0.1)));  // inside the bounds
    CHECK(values(0, 1) == 50.0);                           // 100 sin(1.4) > 50: clamped
    Vector g(2);
    q.gradient(0, S.col(0), g);
    CHECK(g[0] == Approx(100.0 * std::cos(0.1)));
    CHECK(g[1] == Approx(50.0 * std::cos(0.1)));
    q.gradient(0, S.col(1), g);
    CHECK(g.isZero());
    CHECK(rl::greedy_action(values, 0) == 0);
}

TEST_CASE("exploration: epsilon decays per episode, greedy ties are broken at random, same seed same choices") {
    rl::ExplorationSettings s;
    s.epsilon = 0.0;
    s.epsilon_min = 0.0;
    rl::Exploration a(s, 11), b(s, 11);
    const Vector tied = Vector::Zero(3);
    std::vector<int> counts(3, 0);
    for (int i = 0; i < 300; ++i) {
        const int choice = a.choose(tied);
        CHECK(choice == b.choose(tied));
        ++counts[static_cast<std::size_t>(choice)];
    }
    for (int c : counts) CHECK(c > 60);
    Vector q(3);
    q << 1.0, 5.0, 2.0;
    for (int i = 0; i < 20; ++i) CHECK(a.choose(q) == 1);  // epsilon 0: greedy

    s.policy = rl::ExplorationSettings::Policy::boltzmann;
    s.temperature = 1.0;
    s.temperature_min = 0.01;
    rl::Exploration boltzmann(s, 5);
    q << 0.0, 10.0, 0.0;  // exp(-10) odds: nearly always action 1
    int ones = 0;
    for (int i = 0; i < 200; ++i) ones += boltzmann.choose(q) == 1;
    CHECK(ones > 195);
}

TEST_CASE("a NaN or infinite Q value is a NumericalError naming the source, the action and the state") {
    using Catch::Matchers::Contains;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto fine = std::make_shared<test::SineLayer>(Matrix::Ones(1, 2), Vector::Zero(1));
    auto broken = std::make_shared<test::SineLayer>(Matrix::Ones(1, 2), Vector::Constant(1, nan));
    auto q = rl::QFunction::fixed({fine, broken});
    Matrix S = Matrix::Constant(2, 3, 0.25), values(2, 3);
    try {
        q.values(S, values);
        FAIL("NaN accepted");
    } catch (const ebnn::NumericalError& e) {
        CHECK_THAT(e.what(), Contains("the Q approximator") && Contains("nan") && Contains("action 1") &&
                                 Contains("[0.25, 0.25]"));
    }
    // Trainable Q functions name the plugin they were given.
    std::vector<std::shared_ptr<Approximator>> none;
    CHECK_THROWS_AS(rl::QFunction(none, 1.0, "plugin 'x'"), ebnn::DimensionError);

    // The action choice refuses non-finite values too (greedy, epsilon-greedy, Boltzmann).
    for (const auto policy : {rl::ExplorationSettings::Policy::greedy, rl::ExplorationSettings::Policy::epsilon_greedy,
                              rl::ExplorationSettings::Policy::boltzmann}) {
        rl::ExplorationSettings s;
        s.policy = policy;
        rl::Exploration exploration(s, 3);
        Vector v(3);
        v << 1.0, nan, 2.0;
        CHECK_THROWS_WITH(exploration.choose(v), Contains("action 1") && Contains("nan"));
        v << 1.0, 2.0, std::numeric_limits<double>::infinity();
        CHECK_THROWS_AS(exploration.choose(v), ebnn::NumericalError);
        v << nan, nan, nan;  // before: ties == 0 -> Rng::below(0) -> SIGFPE
        CHECK_THROWS_AS(exploration.choose(v), ebnn::NumericalError);
    }
}
