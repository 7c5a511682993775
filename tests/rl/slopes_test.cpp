// Eq. (7) slopes, computed by chained VJPs, against finite differences of the
// explained Eq. (4) target.
//
// The reference: for step t of an episode whose later states are produced by
// the action models themselves (s_{k+1} = f_{a_k}^sens(s_k)), let
//   Y_t(s) = Eq. (4)'s target y_t computed on the states s_t := s,
//            s_{k+1} := f_{a_k}^sens(s_k) for k >= t (same actions a_k),
//   with the terminal pay-off replaced by its explanation
//   payoff_scale * f_{a_{T-1}}^pay-off(s_{T-1}), and for a truncated episode
//   the bootstrap gamma * max_a Q(s_T, a) taken at the predicted s_T.
// Then Eq. (7) is exactly dY_t/ds at the recorded s_t (max is differentiable
// away from ties, where its derivative is that of the arg-max action, a^).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>

#include "ebnn/finite_difference.hpp"
#include "ebnn/rl/td_targets.hpp"
#include "test_models.hpp"

using namespace ebnn;

namespace {

constexpr double kPayoffScale = 2.0;

struct World {
    std::shared_ptr<rl::ActionModels> models;
    rl::QFunction q = rl::QFunction::fixed({std::make_shared<test::SineLayer>(Matrix::Ones(1, 2), Vector::Zero(1))});
};

World make_world() {
    Matrix A0(3, 2), A1(3, 2), Q0(1, 2), Q1(1, 2);
    A0 << 0.9, 0.2, -0.3, 0.8, 0.5, -0.4;
    A1 << 0.7, -0.5, 0.4, 1.1, -0.6, 0.3;
    Q0 << 1.3, -0.7;
    Q1 << -0.4, 1.2;
    Vector c0(3), c1(3);
    c0 << 0.1, -0.2, 0.05;
    c1 << -0.1, 0.3, -0.05;
    World w;
    w.models = std::make_shared<rl::ActionModels>(
        std::vector<std::shared_ptr<const DifferentiableModel>>{std::make_shared<test::SineLayer>(A0, c0),
                                                                std::make_shared<test::SineLayer>(A1, c1)},
        2, kPayoffScale);
    w.q = rl::QFunction::fixed({std::make_shared<test::SineLayer>(Q0, Vector::Constant(1, 0.2)),
                                std::make_shared<test::SineLayer>(Q1, Vector::Constant(1, -0.1))},
                               3.0);
    return w;
}

Vector next_state(const rl::ActionModels& m, int a, ConstVectorRef s) {
    return m.model(a).predict(s).head(2);
}

double max_q(const rl::QFunction& q, ConstVectorRef s) {
    Matrix v(q.action_count(), 1);
    q.values(s, v);
    return v.col(0).maxCoeff();
}

// Y_t(s) as defined at the top of this file.
double explained_target(const World& w, const rl::Episode& ep, Index t, ConstVectorRef s_t, const rl::TdSettings& td) {
    const Index T = ep.length();
    std::vector<Vector> s{s_t};
    for (Index k = t; k < T; ++k) s.push_back(next_state(*w.models, ep.actions[static_cast<std::size_t>(k)], s.back()));
    // s[k - t] is the state at time k.
    double y = 0.0;
    for (Index k = T - 1; k >= t; --k) {
        const auto& sk = s[static_cast<std::size_t>(k - t)];
        const auto& sk1 = s[static_cast<std::size_t>(k - t + 1)];
        if (k == T - 1)
            y = ep.terminated ? kPayoffScale * w.models->model(ep.actions.back()).predict(sk)[2]
                              : td.gamma * max_q(w.q, sk1);
        else
            y = td.gamma * ((1.0 - td.lambda) * max_q(w.q, sk1) + td.lambda * y);
    }
    return y;
}

rl::Episode rollout(const World& w, std::vector<int> actions, bool terminated) {
    rl::Episode ep;
    ep.actions = std::move(actions);
    const Index T = ep.length();
    ep.states.resize(2, T + 1);
    ep.states.col(0) << 0.3, -0.6;
    for (Index t = 0; t < T; ++t)
        ep.states.col(t + 1) = next_state(*w.models, ep.actions[static_cast<std::size_t>(t)], ep.states.col(t));
    ep.rewards = Vector::Zero(T);
    ep.terminated = terminated;
    return ep;
}

void check_slopes(bool terminated, const rl::TdSettings& td) {
    const World w = make_world();
    const rl::Episode ep = rollout(w, {0, 1, 1, 0}, terminated);
    const Matrix values = rl::episode_q_values(ep, w.q);
    const Matrix g = rl::td_slopes(ep, values, w.q, *w.models, td);
    REQUIRE(g.rows() == 2);
    REQUIRE(g.cols() == ep.length());
    for (Index t = 0; t < ep.length(); ++t) {
        const Vector numeric = numerical_gradient(
            [&](ConstVectorRef s) { return explained_target(w, ep, t, s, td); }, ep.states.col(t), 1e-6);
        INFO("step " << t << ": Eq. 7 " << g.col(t).transpose() << " vs finite differences " << numeric.transpose());
        CHECK(relative_error(g.col(t), numeric) < 1e-6);
        CHECK(numeric.norm() > 1e-3);  // the check is not vacuous
    }
    // Y_t at the recorded states reproduces the slope path's own targets when
    // the pay-off is explained exactly (sanity check of the reference).
    if (!terminated) {
        const Vector y = rl::td_targets(ep, values, td);
        for (Index t = 0; t < ep.length(); ++t) CHECK(explained_target(w, ep, t, ep.states.col(t), td) == Approx(y[t]));
    }
}

}  // namespace

TEST_CASE("Eq. 7 slopes equal finite differences of the explained Eq. 4 target (terminated episode)") {
    check_slopes(true, {0.9, 0.7});
    check_slopes(true, {0.8, 0.0});
    check_slopes(true, {0.95, 1.0});
}

TEST_CASE("Eq. 7 slopes equal finite differences of the explained Eq. 4 target (truncated episode)") {
    check_slopes(false, {0.9, 0.7});
    check_slopes(false, {0.7, 0.3});
}

TEST_CASE("delta modes: per step, or accumulated along the lambda chain") {
    rl::Episode ep;
    ep.actions = {0, 0, 0};
    ep.states = Matrix::Zero(1, 4);
    ep.rewards = Vector::Zero(3);
    ep.terminated = true;
    ep.step_errors = Vector(3);
    ep.step_errors << 0.1, 0.2, 0.4;
    const rl::TdSettings td{0.9, 0.5};
    CHECK(rl::explanation_errors(ep, rl::DeltaMode::step, td) == ep.step_errors);
    const Vector chain = rl::explanation_errors(ep, rl::DeltaMode::chain, td);
    CHECK(chain[2] == Approx(0.4));
    CHECK(chain[1] == Approx(0.2 + 0.45 * 0.4));
    CHECK(chain[0] == Approx(0.1 + 0.45 * (0.2 + 0.45 * 0.4)));
}

TEST_CASE("action models are a domain theory: transitions explained with delta, parts as chain stages") {
    const World w = make_world();
    const Vector s = (Vector(2) << 0.3, -0.6).finished();
    const Vector s_next = (Vector(2) << 0.1, 0.2).finished();
    for (int a = 0; a < 2; ++a) {
        const Vector full = w.models->model(a).predict(s);
        CHECK(w.models->sensation(a).predict(s) == full.head(2));
        CHECK(w.models->payoff(a).predict(s)[0] == full[2]);
        // Explaining s -> (s_next, r): the prediction of [s_next; r / payoff_scale] and its RMS error.
        const Explanation e = w.models->explain(a, s, s_next, 1.5);
        const Vector observed = (Vector(3) << 0.1, 0.2, 1.5 / kPayoffScale).finished();
        CHECK(e.value == full);
        CHECK(e.delta == Approx(std::sqrt((full - observed).squaredNorm() / 3.0)));
        CHECK(w.models->transition_error(a, s, s_next, 1.5) == e.delta);
        CHECK(w.models->theory(a).explain(s, observed).delta == e.delta);
        Vector observed_into(3), value_into(3);
        CHECK(w.models->explain_into(a, s, s_next, 1.5, observed_into, value_into) == e.delta);
        CHECK(observed_into == observed);
        CHECK(value_into == full);
        // The parts' VJPs are f_a's VJP with the cotangent padded by zeros.
        const Vector c = (Vector(2) << 0.7, -1.1).finished();
        CHECK(w.models->sensation(a).vjp_at(s, c) == w.models->model(a).vjp_at(s, (Vector(3) << c, 0.0).finished()));
        CHECK(w.models->payoff(a).vjp_at(s, Vector::Constant(1, kPayoffScale)) ==
              w.models->model(a).vjp_at(s, (Vector(3) << 0.0, 0.0, kPayoffScale).finished()));
    }
}

TEST_CASE("Eq. 7 is one VJP of f_a per step with the lookahead's cotangent, bit for bit") {
    const World w = make_world();
    const rl::TdSettings td{0.9, 0.7};
    for (const bool terminated : {true, false}) {
        const rl::Episode ep = rollout(w, {0, 1, 1, 0}, terminated);
        const Matrix values = rl::episode_q_values(ep, w.q);
        const Matrix g = rl::td_slopes(ep, values, w.q, *w.models, td);
        const Index T = ep.length();
        for (Index t = T - 1; t >= 0; --t) {
            const auto& f = w.models->model(ep.actions[static_cast<std::size_t>(t)]);
            Vector padded = Vector::Zero(3);
            if (t == T - 1 && terminated) {
                padded[2] = kPayoffScale;
            } else {
                Vector grad_q(2);
                w.q.gradient(rl::greedy_action(values, t + 1), ep.states.col(t + 1), grad_q);
                padded.head(2) = t == T - 1 ? Vector(td.gamma * grad_q)
                                            : Vector(td.gamma * ((1.0 - td.lambda) * grad_q + td.lambda * g.col(t + 1)));
            }
            CHECK(g.col(t) == f.vjp_at(ep.states.col(t), padded));
        }
    }
}
