// Eq. (4) targets on hand-computed 3-step episodes, terminated and truncated.
#include <catch2/catch.hpp>

#include "ebnn/rl/td_targets.hpp"

using namespace ebnn;

namespace {

rl::Episode three_steps(bool terminated, double last_reward) {
    rl::Episode ep;
    ep.states = Matrix::Zero(1, 4);  // states do not matter: Q values are given
    ep.actions = {0, 1, 0};
    ep.rewards = Vector::Zero(3);
    ep.rewards[2] = last_reward;
    ep.terminated = terminated;
    return ep;
}

// Q(s_t, a) for a = 0, 1 (rows) and t = 0..3 (columns).
Matrix q_values() {
    Matrix q(2, 4);
    q << 1.0, 2.0, 3.0, 4.0,  //
        0.5, 5.0, -1.0, 10.0;
    return q;
}

}  // namespace

TEST_CASE("Eq. 4 on a terminated 3-step episode uses the actual pay-off at the end") {
    const rl::TdSettings s{0.9, 0.7};
    const Vector y = rl::td_targets(three_steps(true, 100.0), q_values(), s);
    // y2 = 100; y1 = .9 (.3 max(3,-1) + .7 y2) = 63.81; y0 = .9 (.3 max(2,5) + .7 y1) = 41.55030
    REQUIRE(y.size() == 3);
    CHECK(y[2] == Approx(100.0));
    CHECK(y[1] == Approx(63.81));
    CHECK(y[0] == Approx(41.5503));

    const Vector failed = rl::td_targets(three_steps(true, -100.0), q_values(), s);
    // y2 = -100; y1 = .9 (.9 - 70) = -62.19; y0 = .9 (1.5 + .7 y1) = -37.8297
    CHECK(failed[2] == Approx(-100.0));
    CHECK(failed[1] == Approx(-62.19));
    CHECK(failed[0] == Approx(-37.8297));
}

TEST_CASE("Eq. 4 on a truncated 3-step episode bootstraps from max_a Q(s_T, a)") {
    const rl::TdSettings s{0.9, 0.7};
    const Vector y = rl::td_targets(three_steps(false, 0.0), q_values(), s);
    // y2 = .9 max(4,10) = 9; y1 = .9 (.3*3 + .7*9) = 6.48; y0 = .9 (.3*5 + .7*6.48) = 5.4324
    CHECK(y[2] == Approx(9.0));
    CHECK(y[1] == Approx(6.48));
    CHECK(y[0] == Approx(5.4324));
}

TEST_CASE("Eq. 4 with lambda = 0 is one-step Q-learning (Eq. 3), lambda = 1 is the discounted return") {
    const Vector one_step = rl::td_targets(three_steps(true, 100.0), q_values(), {0.9, 0.0});
    CHECK(one_step[1] == Approx(0.9 * 3.0));
    CHECK(one_step[0] == Approx(0.9 * 5.0));
    const Vector mc = rl::td_targets(three_steps(true, 100.0), q_values(), {0.9, 1.0});
    CHECK(mc[0] == Approx(81.0));
}
