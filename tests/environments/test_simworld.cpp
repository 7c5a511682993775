// simworld through the plugin registry: sensing on hand-checked poses, swept
// collisions, termination and truncation, determinism, parameter errors, and
// the calibration of the defaults (random policy fails, a decent one succeeds).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "config_refusal.hpp"
#include "ebnn/error.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "environment_test_support.hpp"
#include "simworld/policies.hpp"

using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

using std::numbers::pi;
constexpr double diag = 10.0 * std::numbers::sqrt2;  // default distance scale

using ebnn::test::registry;

std::shared_ptr<ebnn::Environment> make_simworld(json params = json::object()) {
    return registry().create_environment("simworld", params);
}

/// A start region that is one pose, so reset() puts the robot exactly there.
json at_pose(double x, double y, double heading_deg, json extra = json::object()) {
    extra["start_region"] = {{"x", {x, x}}, {"y", {y, y}}, {"heading_deg", {heading_deg, heading_deg}}};
    return extra;
}

void check_pose(const ebnn::Info& info, double x, double y, double h) {
    REQUIRE(info.contains("pose"));
    CHECK(info["pose"][0].get<double>() == Approx(x).margin(1e-12));
    CHECK(info["pose"][1].get<double>() == Approx(y).margin(1e-12));
    CHECK(info["pose"][2].get<double>() == Approx(h).margin(1e-12));
}

}  // namespace

TEST_CASE("simworld: dimensions and actions") {
    auto env = make_simworld();
    CHECK(env->observation_dim() == 4);
    CHECK(env->action_count() == 5);
    auto env3 = make_simworld({{"turn_angles_deg", {-45, 0, 45}}});
    CHECK(env3->action_count() == 3);
}

TEST_CASE("simworld: observation of hand-checked poses") {
    SECTION("at (2,2) facing +x: goal (8,8) and obstacle (5,5) both at +45 deg") {
        auto env = make_simworld(at_pose(2, 2, 0));
        const ebnn::Vector o = env->reset(1);
        CHECK(o[0] == Approx(6 * std::sqrt(2.0) / diag));  // 0.6
        CHECK(o[0] == Approx(0.6));
        CHECK(o[1] == Approx(0.25));
        CHECK(o[2] == Approx(0.3));
        CHECK(o[3] == Approx(0.25));
        check_pose(env->reset_info(), 2, 2, 0);
    }
    SECTION("at (2,2) facing +y: both at -45 deg") {
        auto env = make_simworld(at_pose(2, 2, 90));
        const ebnn::Vector o = env->reset(1);
        CHECK(o[1] == Approx(-0.25));
        CHECK(o[3] == Approx(-0.25));
    }
    SECTION("at (8,2) facing -x: goal at -90 deg, obstacle at -45 deg") {
        auto env = make_simworld(at_pose(8, 2, 180));
        const ebnn::Vector o = env->reset(1);
        CHECK(o[0] == Approx(6.0 / diag));
        CHECK(o[1] == Approx(-0.5));
        CHECK(o[2] == Approx(3 * std::sqrt(2.0) / diag));
        CHECK(o[3] == Approx(-0.25));
    }
    SECTION("a numeric distance scale") {
        auto env = make_simworld(at_pose(2, 2, 0, {{"distance_scale", 6.0}}));
        const ebnn::Vector o = env->reset(1);
        CHECK(o[0] == Approx(std::sqrt(2.0)));  // 6 sqrt2 / 6
    }
}

TEST_CASE("simworld: kinematics of one step: turn, then move") {
    auto env = make_simworld(at_pose(2, 2, 0));
    env->reset(0);
    auto r = env->step(2);  // straight
    check_pose(r.info, 2.5, 2, 0);
    CHECK(r.reward == 0.0);
    CHECK_FALSE(r.terminated);
    CHECK_FALSE(r.truncated);
    CHECK_FALSE(r.info.contains("event"));
    r = env->step(4);  // +60 deg
    check_pose(r.info, 2.5 + 0.5 * std::cos(pi / 3), 2 + 0.5 * std::sin(pi / 3), pi / 3);
    r = env->step(0);  // -60 deg
    check_pose(r.info, 2.5 + 0.5 * std::cos(pi / 3) + 0.5, 2 + 0.5 * std::sin(pi / 3), 0);
    // The observation is that of the new pose: the obstacle centre (5,5) seen from there.
    const double x = 3.25, y = 2 + 0.5 * std::sin(pi / 3);
    CHECK(r.observation[2] == Approx(std::hypot(5 - x, 5 - y) / diag));
    CHECK(r.observation[3] == Approx(std::atan2(5 - y, 5 - x) / pi));
}

TEST_CASE("simworld: reaching the goal terminates with +100") {
    auto env = make_simworld(at_pose(8, 5.5, 90));  // goal (8,8) r=1: its edge is 1.5 ahead
    env->reset(0);
    CHECK_FALSE(env->step(2).terminated);
    CHECK_FALSE(env->step(2).terminated);
    const auto r = env->step(2);
    CHECK(r.terminated);
    CHECK_FALSE(r.truncated);
    CHECK(r.reward == 100.0);
    CHECK(r.info["event"] == "goal");
    check_pose(r.info, 8, 7, pi / 2);
    CHECK(r.observation[0] == Approx(1.0 / diag));
    CHECK_THROWS_AS(env->step(2), ebnn::Error);  // the episode is over
}

TEST_CASE("simworld: a step through the obstacle collides even if it ends beyond it") {
    // Obstacle r=0.1 at (5,2), robot r=0.1, step 2: from x=3.9 the end point
    // x=5.9 is clear of the obstacle, but the segment passes through it.
    const json p = at_pose(3.9, 2, 0, {{"obstacle", {{"center", {5, 2}}, {"radius", 0.1}}},
                                       {"robot_radius", 0.1},
                                       {"step_length", 2.0}});
    auto env = make_simworld(p);
    env->reset(0);
    const auto r = env->step(2);
    CHECK(r.terminated);
    CHECK(r.reward == -100.0);
    CHECK(r.info["event"] == "collision");
    check_pose(r.info, 4.8, 2, 0);  // stopped at first contact: 5 - 0.1 - 0.1
    SECTION("and a step that passes beside it does not") {
        auto env2 = make_simworld(at_pose(3.9, 2.25, 0, p));
        env2->reset(0);
        const auto r2 = env2->step(2);
        CHECK_FALSE(r2.terminated);
        check_pose(r2.info, 5.9, 2.25, 0);
    }
}

TEST_CASE("simworld: touching a wall with the body is a collision") {
    auto env = make_simworld(at_pose(1, 5, 180));  // robot r=0.25, step 0.5, facing the x=0 wall
    env->reset(0);
    CHECK_FALSE(env->step(2).terminated);  // centre at x=0.5: body clear
    const auto r = env->step(2);
    CHECK(r.terminated);
    CHECK(r.reward == -100.0);
    CHECK(r.info["event"] == "collision");
    check_pose(r.info, 0.25, 5, pi);
}

TEST_CASE("simworld: the step cap truncates, it does not terminate") {
    auto env = make_simworld(at_pose(2, 2, 0, {{"max_steps", 4}}));
    env->reset(0);
    for (int t = 1; t <= 3; ++t) {
        const auto r = env->step(t % 2 ? 4 : 0);  // zig-zag, away from everything
        REQUIRE_FALSE(r.terminated);
        REQUIRE_FALSE(r.truncated);
    }
    const auto r = env->step(4);
    CHECK(r.truncated);
    CHECK_FALSE(r.terminated);
    CHECK(r.reward == 0.0);
    CHECK(r.info["event"] == "timeout");
    CHECK(r.info["step"] == 4);
    CHECK_THROWS_AS(env->step(0), ebnn::Error);
    env->reset(0);  // a new episode can start
    CHECK_FALSE(env->step(0).truncated);
}

TEST_CASE("simworld: bad actions are refused") {
    auto env = make_simworld();
    env->reset(3);
    CHECK_THROWS_AS(env->step(5), ebnn::DimensionError);
    CHECK_THROWS_AS(env->step(-1), ebnn::DimensionError);
}

TEST_CASE("simworld: deterministic under a seed") {
    auto run = [](std::uint64_t seed) {
        auto env = make_simworld();
        std::vector<double> trace;
        auto push = [&](const ebnn::Vector& o) { trace.insert(trace.end(), o.data(), o.data() + o.size()); };
        push(env->reset(seed));
        const std::vector<int> actions{2, 3, 1, 2, 4, 0, 2, 2, 3, 1, 2, 2};
        for (int a : actions) {
            auto r = env->step(a);
            push(r.observation);
            trace.push_back(r.reward);
            if (r.terminated || r.truncated) break;
        }
        return trace;
    };
    CHECK(run(42) == run(42));
    CHECK(run(7) == run(7));
    CHECK(run(42) != run(43));

    SECTION("start poses lie in the start region, free of collisions, and vary") {
        auto env = make_simworld();
        double min_x = 1e9, max_x = -1e9, min_h = 1e9, max_h = -1e9;
        for (std::uint64_t s = 0; s < 300; ++s) {
            env->reset(s);
            const auto pose = env->reset_info()["pose"];
            const double x = pose[0], y = pose[1], h = pose[2];
            REQUIRE(x >= 1.0);
            REQUIRE(x <= 4.0);
            REQUIRE(y >= 1.0);
            REQUIRE(y <= 4.0);
            REQUIRE(std::hypot(x - 5, y - 5) > 1.25 + 0.25);
            min_x = std::min(min_x, x), max_x = std::max(max_x, x);
            min_h = std::min(min_h, h), max_h = std::max(max_h, h);
        }
        CHECK(max_x - min_x > 2.5);
        CHECK(max_h - min_h > 1.8 * pi);
    }
}

TEST_CASE("simworld: bad parameters are refused with ConfigError naming the JSON path") {
    auto refused = [](const json& p, const std::string& path) { ebnn::test::check_refused(make_simworld, p, path); };
    refused({{"step_length", -1.0}}, "/step_length");
    refused({{"max_steps", 0}}, "/max_steps");
    refused({{"max_steps", 4294967297LL}}, "/max_steps");  // 2^32 + 1 would wrap to 1 as an int
    refused({{"turn_angles_deg", json::array()}}, "/turn_angles_deg");
    refused({{"goal", {{"radius", "big"}}}}, "/goal/radius");
    refused({{"goal", {{"center", {20, 20}}}}}, "/goal");
    refused({{"obstacle", {{"center", {0.5, 5}}}}}, "/obstacle");
    refused({{"start_region", {{"x", {3, 1}}}}}, "/start_region/x");
    refused({{"start_region", {{"y", {-1, 3}}}}}, "/start_region/y");
    refused({{"start_region", {{"x", {5, 5}}, {"y", {5, 5}}}}}, "/start_region");  // inside the obstacle
    refused({{"distance_scale", "huge"}}, "/distance_scale");
    refused({{"arena", 3}}, "arena");  // unknown property
}

TEST_CASE("simworld: defaults make a random policy fail and a decent policy succeed quickly") {
    auto env = make_simworld();
    const std::vector<double> turns{-pi / 3, -pi / 6, 0, pi / 6, pi / 3};
    const int episodes = 300;
    int random_goals = 0, heading_goals = 0;
    long heading_steps = 0;
    for (int s = 0; s < episodes; ++s) {
        ebnn::Rng rng(ebnn::derive_seed(static_cast<std::uint64_t>(s), "probe-policy"));
        for (int policy = 0; policy < 2; ++policy) {
            ebnn::Vector o = env->reset(static_cast<std::uint64_t>(s));
            for (int t = 1;; ++t) {
                const int a = policy == 0 ? ebnn::simworld::random_policy(rng, 5)
                                          : ebnn::simworld::heading_policy(o, turns, diag, 1.25 + 0.25 + 0.3);
                const auto r = env->step(a);
                o = r.observation;
                if (!(r.terminated || r.truncated)) continue;
                if (r.info["event"] == "goal") {
                    (policy == 0 ? random_goals : heading_goals) += 1;
                    if (policy == 1) heading_steps += t;
                }
                break;
            }
        }
    }
    // Measured over 1000 seeds (simworld-probe): random 0.9 %, heading 99.1 % in 16.2 steps.
    CHECK(random_goals < episodes / 20);
    CHECK(heading_goals > episodes * 9 / 10);
    const double mean_steps = static_cast<double>(heading_steps) / std::max(1, heading_goals);
    CHECK(mean_steps > 10.0);
    CHECK(mean_steps < 30.0);
}
