// xavier through the plugin registry: the 46-value percept (ranges and
// hand-checked readings with noise off), kinematics, marker loss and halting,
// the avoidance routine, seeded noise, parameter errors, calibration.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "config_refusal.hpp"
#include "ebnn/error.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "environment_test_support.hpp"
#include "xavier/policies.hpp"

using nlohmann::json;
using Catch::Matchers::Contains;

namespace {

using std::numbers::pi;
constexpr int kCamera = ebnn::xavier::kSonars + ebnn::xavier::kLaserValues;

using ebnn::test::registry;

std::shared_ptr<ebnn::Environment> make_xavier(const json& params = json::object()) {
    return registry().create_environment("xavier", params);
}

/// Noise and delays off, start at (2, 3) facing the marker at (7, 3).
json quiet(json extra = json::object()) {
    json p = {{"sonar", {{"noise", 0.0}, {"corruption_probability", 0.0}}},
              {"laser", {{"noise", 0.0}}},
              {"camera", {{"angle_noise_deg", 0.0}}},
              {"delay_s", {0.0, 0.0}},
              {"start_region", {{"x", {2.0, 2.0}}, {"y", {3.0, 3.0}}, {"heading_spread_deg", 0.0}}}};
    p.merge_patch(extra);
    return p;
}

double sonar_reading(double d) { return std::log(d / 0.1) / std::log(5.0 / 0.1); }

double camera_bearing(const ebnn::Vector& o) { return ebnn::xavier::decode_bearing(o, 120.0 * pi / 180.0); }

}  // namespace

TEST_CASE("xavier: 46 values, 7 actions, every value in [0, 1]") {
    auto env = make_xavier();
    REQUIRE(env->observation_dim() == 46);
    REQUIRE(env->action_count() == 7);
    int lost = 0;
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
        ebnn::Rng rng(seed + 1000);
        ebnn::Vector o = env->reset(seed);
        REQUIRE(o.size() == 46);
        REQUIRE(o.segment(kCamera, 12).maxCoeff() > 0.5);  // the start sees the marker
        for (;;) {
            const auto r = env->step(static_cast<int>(rng.below(7)));
            o = r.observation;
            REQUIRE(o.size() == 46);
            REQUIRE(o.minCoeff() >= 0.0);
            REQUIRE(o.maxCoeff() <= 1.0);
            const bool seen = o.segment(kCamera, 12).maxCoeff() > 0.0;
            if (r.terminated && r.info["event"] == "lost_marker") {
                REQUIRE_FALSE(seen);  // zeros when not visible
                REQUIRE(r.reward == -100.0);
                ++lost;
            } else {
                REQUIRE(seen);
            }
            if (r.terminated || r.truncated) break;
        }
    }
    CHECK(lost > 20);  // a random policy mostly loses the marker
}

TEST_CASE("xavier: hand-checked percept with the noise off") {
    auto env = make_xavier(quiet());
    const ebnn::Vector o = env->reset(3);
    const auto pose = env->reset_info()["pose"];
    CHECK(pose[0] == 2.0);
    CHECK(pose[1] == 3.0);
    CHECK(pose[2].get<double>() == Approx(0.0).margin(1e-15));
    // Sonar i looks at 15 i deg; distances from the body (radius 0.25).
    CHECK(o[0] == Approx(sonar_reading(5.0 - 0.1 - 0.25)));  // the marker (radius 0.1) at 5 m
    CHECK(o[6] == Approx(sonar_reading(3.0 - 0.25)));        // the y = 6 wall
    CHECK(o[12] == Approx(sonar_reading(2.0 - 0.25)));       // the x = 0 wall
    CHECK(o[18] == Approx(sonar_reading(3.0 - 0.25)));       // the y = 0 wall
    CHECK(o[3] == Approx(sonar_reading(3.0 * std::sqrt(2.0) - 0.25)));  // 45 deg: the y = 6 wall
    CHECK(o[9] == Approx(sonar_reading(2.0 * std::sqrt(2.0) - 0.25)));  // 135 deg: the x = 0 wall

    // Laser: everything ahead is beyond its 4 m range.
    for (int k = 0; k < 10; ++k) CHECK(o[24 + k] == Approx(1.0));
    // Camera: bearing 0 lies between the centres -5 and +5 deg (spacing 10, width 10).
    CHECK(o[kCamera + 5] == Approx(std::exp(-0.125)));
    CHECK(o[kCamera + 6] == Approx(std::exp(-0.125)));
    CHECK(o[kCamera + 0] == Approx(std::exp(-0.5 * 5.5 * 5.5)));
    CHECK(camera_bearing(o) == Approx(0.0).margin(1e-12));
}

TEST_CASE("xavier: an action turns and drives for its duration") {
    auto env = make_xavier(quiet());
    env->reset(0);
    auto r = env->step(3);  // straight at 0.15 m/s for 3 s
    CHECK(r.info["pose"][0].get<double>() == Approx(2.45));
    CHECK(r.info["pose"][1].get<double>() == Approx(3.0));
    CHECK(r.info["duration"].get<double>() == 3.0);
    CHECK_FALSE(r.info["avoided"].get<bool>());
    r = env->step(6);  // sharp left: 15 deg/s for 3 s
    CHECK(r.info["pose"][2].get<double>() == Approx(pi / 4));
    CHECK(r.reward == 0.0);
    CHECK_FALSE(r.terminated);
    // The camera now codes the marker on the right: unit j = exp(-(b - c_j)^2 / 2 sigma^2).
    const double x = r.info["pose"][0], y = r.info["pose"][1];
    const double b = std::atan2(3.0 - y, 7.0 - x) - pi / 4, spacing = pi * 120.0 / 180.0 / 12.0;
    for (int j = 0; j < 12; ++j) {
        const double z = (b - (-pi / 3 + spacing * (j + 0.5))) / spacing;
        CHECK(r.observation[kCamera + j] == Approx(std::exp(-0.5 * z * z)).margin(1e-12));
    }
    CHECK(camera_bearing(r.observation) == Approx(b).margin(0.05));  // the decoder is biased near the edges
}

TEST_CASE("xavier: losing the marker from view ends the episode with -100") {
    auto env = make_xavier(quiet());
    env->reset(0);
    auto r = env->step(6);  // +45 deg: the marker at about -45 deg, still in the 120 deg field
    REQUIRE_FALSE(r.terminated);
    r = env->step(6);  // +90 deg: the marker behind the field's edge
    CHECK(r.terminated);
    CHECK_FALSE(r.truncated);
    CHECK(r.reward == -100.0);
    CHECK(r.info["event"] == "lost_marker");
    CHECK(r.observation.segment(kCamera, 12).isZero(0));
    CHECK_THROWS_AS(env->step(3), ebnn::Error);
}

TEST_CASE("xavier: halting in front of the marker ends the episode with +100") {
    auto env = make_xavier(quiet());
    ebnn::Vector o = env->reset(0);
    const auto params = ebnn::xavier::Params::from_json(registry().resolve_params("xavier", quiet()));
    ebnn::StepResult r;
    int steps = 0;
    do {
        r = env->step(ebnn::xavier::servo_policy(o, params));
        o = r.observation;
        ++steps;
    } while (!r.terminated && !r.truncated);
    CHECK(r.reward == 100.0);
    CHECK(r.info["event"] == "goal");
    CHECK(steps == 10);  // 4.2 m to the halting distance at 0.45 m per action
    // Halted at the first integration step (1.5 cm) within the 0.8 m halting distance.
    CHECK(r.info["pose"][0].get<double>() >= 7.0 - 0.8 - 1e-9);
    CHECK(r.info["pose"][0].get<double>() <= 7.0 - 0.8 + 0.015 + 1e-9);
}

TEST_CASE("xavier: the step cap truncates") {
    auto env = make_xavier(quiet({{"max_steps", 2}}));
    env->reset(0);
    CHECK_FALSE(env->step(3).truncated);
    const auto r = env->step(3);
    CHECK(r.truncated);
    CHECK_FALSE(r.terminated);
    CHECK(r.info["event"] == "timeout");
}

TEST_CASE("xavier: the avoidance routine overrides the command and never lets the body hit an obstacle") {
    const json box = {{"obstacles", {{"boxes", {{{"min", {3.0, 2.6}}, {"max", {3.6, 3.4}}}}}}}};
    auto env = make_xavier(quiet(box));
    env->reset(0);
    bool avoided = false;
    for (int t = 0; t < 12; ++t) {
        const auto r = env->step(3);  // always "straight", into the box
        avoided = avoided || r.info["avoided"].get<bool>();
        const double x = r.info["pose"][0], y = r.info["pose"][1];
        const double cx = std::clamp(x, 3.0, 3.6), cy = std::clamp(y, 2.6, 3.4);
        REQUIRE(std::hypot(x - cx, y - cy) >= 0.25 - 1e-12);
        if (r.terminated || r.truncated) break;
    }
    CHECK(avoided);
    // The sonar sees the box: straight ahead at 1 m minus the body radius.
    auto env2 = make_xavier(quiet(box));
    const ebnn::Vector o = env2->reset(0);
    CHECK(o[0] == Approx(sonar_reading(1.0 - 0.25)));
    // Laser sector 5 (0..6 deg left of centre): rays at 1, 3, 5 deg hit the box face x = 3.
    double expected = 0.0;
    for (double a : {1.0, 3.0, 5.0}) expected += (1.0 / std::cos(a * pi / 180.0) - 0.25) / 4.0 / 3.0;
    CHECK(o[24 + 5] == Approx(expected));
}

TEST_CASE("xavier: noise and delays are seeded by reset(seed)") {
    auto run = [](const json& params, std::uint64_t seed) {
        auto env = make_xavier(params);
        std::vector<double> trace;
        auto push = [&](const ebnn::Vector& o) { trace.insert(trace.end(), o.data(), o.data() + o.size()); };
        push(env->reset(seed));
        for (int a : {3, 4, 2, 3, 3}) {
            const auto r = env->step(a);
            push(r.observation);
            trace.push_back(r.info["duration"].get<double>());
            if (r.terminated || r.truncated) break;
        }
        return trace;
    };
    CHECK(run(json::object(), 5) == run(json::object(), 5));
    CHECK(run(json::object(), 5) != run(json::object(), 6));
    // With the start fixed and the noise off, the seed changes nothing.
    CHECK(run(quiet(), 5) == run(quiet(), 6));
    // Noise on, start fixed: same seed same percepts, other seed other percepts.
    const json noisy_fixed = {{"start_region", {{"x", {2.0, 2.0}}, {"y", {3.0, 3.0}}, {"heading_spread_deg", 0.0}}}};
    CHECK(run(noisy_fixed, 5) == run(noisy_fixed, 5));
    CHECK(run(noisy_fixed, 5) != run(noisy_fixed, 6));
}

TEST_CASE("xavier: a randomized marker moves between episodes and stays in its region") {
    auto env = make_xavier({{"marker", {{"randomize", true}}}});
    double min_y = 1e9, max_y = -1e9;
    for (std::uint64_t s = 0; s < 50; ++s) {
        env->reset(s);
        const auto m = env->reset_info()["marker"];
        REQUIRE(m[0].get<double>() >= 5.5);
        REQUIRE(m[0].get<double>() <= 7.5);
        min_y = std::min(min_y, m[1].get<double>()), max_y = std::max(max_y, m[1].get<double>());
    }
    CHECK(max_y - min_y > 2.5);
}

TEST_CASE("xavier: bad parameters are refused with ConfigError naming the JSON path") {
    auto refused = [](const json& p, const std::string& path) { ebnn::test::check_refused(make_xavier, p, path); };
    refused({{"actions", {{"speed_m_s", {0.1, 0.2}}}}}, "/actions");
    refused({{"marker", {{"position", {9.0, 3.0}}}}}, "/marker/position");
    refused({{"obstacles", {{"boxes", {{{"min", {3.0, 3.0}}, {"max", {2.0, 4.0}}}}}}}}, "/obstacles/boxes/0");
    refused({{"obstacles", {{"circles", {{{"center", {3.0, 3.0}}}}}}}}, "/obstacles/circles/0");
    refused({{"goal", {{"distance_m", 0.3}}}}, "/goal/distance_m");
    refused({{"sonar", {{"corruption_probability", 1.5}}}}, "/sonar/corruption_probability");
    refused({{"start_region", {{"x", {7.0, 7.0}}, {"y", {3.0, 3.0}}}}}, "/start_region");  // on the marker
    refused({{"laser_field", 30}}, "laser_field");
    refused({{"max_steps", 4294967297LL}}, "/max_steps");  // 2^32 + 1 would wrap to 1 as an int
    refused({{"laser", {{"rays_per_value", 1000000000000LL}}}}, "/laser/rays_per_value");
}

TEST_CASE("xavier: defaults make a random policy fail and camera servoing succeed in a few actions") {
    auto measure = [](const json& params, bool servo) {
        auto env = make_xavier(params);
        const auto p = ebnn::xavier::Params::from_json(registry().resolve_params("xavier", params));
        int goals = 0, steps = 0;
        for (std::uint64_t s = 0; s < 100; ++s) {
            ebnn::Rng rng(ebnn::derive_seed(s, "probe-policy"));
            ebnn::Vector o = env->reset(s);
            for (int t = 1;; ++t) {
                const auto r = env->step(servo ? ebnn::xavier::servo_policy(o, p) : static_cast<int>(rng.below(7)));
                o = r.observation;
                if (!(r.terminated || r.truncated)) continue;
                if (r.info["event"] == "goal") ++goals, steps += t;
                break;
            }
        }
        return std::pair{goals, goals ? static_cast<double>(steps) / goals : 0.0};
    };
    // Measured over 1000 seeds (xavier-probe): random 1.6 %, servo 100 % in 7.1 actions.
    CHECK(measure(json::object(), false).first < 10);
    const auto [goals, mean_steps] = measure(json::object(), true);
    CHECK(goals >= 95);
    CHECK(mean_steps > 2.0);
    CHECK(mean_steps < 12.0);
    CHECK(measure({{"marker", {{"position", {6.5, 1.5}}}}}, true).first >= 95);  // moved marker
}
