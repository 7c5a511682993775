// simworld's true transition derivatives (ebnn/transition_derivatives.hpp),
// found through the registry by transition_derivatives_of, against central
// finite differences of the simulator: the start pose is moved by +-eps in
// x, y and heading (a one-pose start region), the step is taken, and
// d o'/d o applied to the observation's difference must give the next
// observation's difference.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>

#include "ebnn/registry.hpp"
#include "environment_test_support.hpp"
#include "ebnn/transition_derivatives.hpp"

using nlohmann::json;

namespace {

using ebnn::test::registry;

struct Probe {
    ebnn::Vector observation, next;
    double reward = 0.0;
    bool terminated = false;
};

/// Reset simworld exactly at (x, y, heading_deg) and take one step.
Probe probe(double x, double y, double heading_deg, int action) {
    json params;
    params["start_region"] = {{"x", {x, x}}, {"y", {y, y}}, {"heading_deg", {heading_deg, heading_deg}}};
    auto env = registry().create_environment("simworld", params);
    Probe p;
    p.observation = env->reset(0);
    const auto r = env->step(action);
    p.next = r.observation;
    p.reward = r.reward;
    p.terminated = r.terminated;
    return p;
}

void check_against_simulator(double x, double y, double heading_deg, int action) {
    json params;
    params["start_region"] = {{"x", {x, x}}, {"y", {y, y}}, {"heading_deg", {heading_deg, heading_deg}}};
    auto env = registry().create_environment("simworld", params);
    env->reset(0);
    const auto* oracle = ebnn::transition_derivatives_of(*env);
    REQUIRE(oracle != nullptr);
    const ebnn::TransitionDerivatives d = oracle->transition_derivatives(action);
    REQUIRE(d.next_observation.rows() == 4);
    REQUIRE(d.next_observation.cols() == 4);
    REQUIRE(d.tangent.rows() == 4);
    REQUIRE(d.reward.size() == 4);
    CHECK(d.reward.norm() == 0.0);
    // Nothing across the manifold: J (I - P) = 0, and P is a projector.
    CHECK((d.next_observation * (ebnn::Matrix::Identity(4, 4) - d.tangent)).norm() < 1e-9);
    CHECK((d.tangent * d.tangent - d.tangent).norm() < 1e-9);
    const bool terminal = probe(x, y, heading_deg, action).terminated;
    constexpr double eps = 1e-5;
    const std::array<std::array<double, 3>, 3> moves{{{eps, 0, 0}, {0, eps, 0}, {0, 0, eps * 180 / M_PI}}};
    for (const auto& m : moves) {
        const Probe plus = probe(x + m[0], y + m[1], heading_deg + m[2], action);
        const Probe minus = probe(x - m[0], y - m[1], heading_deg - m[2], action);
        REQUIRE(plus.terminated == terminal);
        REQUIRE(minus.terminated == terminal);
        CHECK(plus.reward == minus.reward);  // d r / d o = 0
        const ebnn::Vector d_obs = (plus.observation - minus.observation) / (2 * eps);
        const ebnn::Vector d_next = (plus.next - minus.next) / (2 * eps);
        INFO("pose (" << x << ", " << y << ", " << heading_deg << "), action " << action << ", move " << m[0]
                      << " " << m[1] << " " << m[2]);
        CHECK((d.tangent * d_obs - d_obs).norm() < 1e-5 * (1 + d_obs.norm()));
        CHECK((d.next_observation * d_obs - d_next).norm() < 1e-5 * (1 + d_next.norm()));
    }
}

}  // namespace

TEST_CASE("simworld: the true transition derivatives agree with finite differences of the simulator") {
    SECTION("free steps from poses around the arena, every action") {
        const std::array<std::array<double, 3>, 4> poses{{{2, 2, 10}, {3.5, 1.5, 100}, {6.5, 3, -150}, {2, 7, 45}}};
        for (const auto& p : poses)
            for (int a = 0; a < 5; ++a) check_against_simulator(p[0], p[1], p[2], a);
    }
    SECTION("a step that ends on the obstacle (a difference of the sweep)") {
        check_against_simulator(3.7, 3.8, 45, 2);  // 0.27 short of touching, moving at it
    }
    SECTION("a step that enters the goal") { check_against_simulator(7.9, 6.7, 80, 2); }
}

TEST_CASE("xavier offers no true transition derivatives") {
    auto env = registry().create_environment("xavier", json::object());
    CHECK(ebnn::transition_derivatives_of(*env) == nullptr);
}
