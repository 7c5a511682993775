// Exploration diagnostics of one episode: how it ended, the spread of Q over
// the actions at the visited states and the share of them where the greedy
// action is a tie (an all-zero Q ties everywhere: a random walk).
#include <catch2/catch.hpp>

#include <memory>

#include "ebnn/rl/exploration_diagnostics.hpp"
#include "test_models.hpp"

using namespace ebnn;

namespace {

// Q_0 = 100 sin(x0), Q_1 = 100 sin(x1), Q_2 = -100: Q_0 and Q_1 tie where x0 = x1.
rl::QFunction three_actions() {
    Matrix a0(1, 2), a1(1, 2), a2 = Matrix::Zero(1, 2);
    a0 << 1.0, 0.0;
    a1 << 0.0, 1.0;
    std::vector<std::shared_ptr<const DifferentiableModel>> models{
        std::make_shared<test::SineLayer>(a0, Vector::Zero(1)), std::make_shared<test::SineLayer>(a1, Vector::Zero(1)),
        std::make_shared<test::SineLayer>(a2, Vector::Constant(1, -1.0))};
    return rl::QFunction::fixed(std::move(models), 100.0);
}

// s_0 ties Q_0 and Q_1, s_1 does not, s_2 (the state after the last step) ties again.
rl::Episode two_steps(bool terminated) {
    rl::Episode ep;
    ep.states.resize(2, 3);
    ep.states << 0.3, 0.3, 0.2,  //
        0.3, 0.1, 0.2;
    ep.actions = {0, 1};
    ep.rewards = Vector::Zero(2);
    ep.terminated = terminated;
    return ep;
}

}  // namespace

TEST_CASE("exploration diagnostics: the end of an episode, the Q spread and the tied share of its visited states") {
    const auto q = three_actions();
    const auto d = rl::diagnose_episode(two_steps(false), false, q);
    CHECK(d.end == rl::EpisodeEnd::timeout);
    // Only s_0 and s_1 were acted on: s_2 is not counted.
    CHECK(d.tied_fraction == 0.5);
    CHECK(d.q_spread == Approx(100.0 * std::sin(0.3) + 100.0));  // max - min is sin(0.3) - (-1) at both
    CHECK(rl::diagnose_episode(two_steps(true), false, q).end == rl::EpisodeEnd::crash);
    CHECK(rl::diagnose_episode(two_steps(true), true, q).end == rl::EpisodeEnd::goal);
    CHECK(std::string(rl::to_string(rl::EpisodeEnd::timeout)) == "timeout");
}

TEST_CASE("exploration diagnostics: an unfitted Q (0 everywhere) ties every visited state") {
    Matrix zero = Matrix::Zero(1, 2);
    std::vector<std::shared_ptr<const DifferentiableModel>> models;
    for (int a = 0; a < 3; ++a) models.push_back(std::make_shared<test::SineLayer>(zero, Vector::Zero(1)));
    const auto d = rl::diagnose_episode(two_steps(false), false, rl::QFunction::fixed(std::move(models), 100.0));
    CHECK(d.tied_fraction == 1.0);
    CHECK(d.q_spread == 0.0);
}
