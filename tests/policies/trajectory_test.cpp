// Greedy trajectories: the same steps and outcome as the greedy rollout the
// learner evaluates with, a pose in every step's info, and the map that
// simworld and xavier describe in reset_info (ebnn/environment.hpp).
#include <catch2/catch.hpp>

#include "ebnn/registry.hpp"
#include "ebnn/rl/trajectory.hpp"

using namespace ebnn;
using nlohmann::json;

namespace {

// Q_a(s) = w_a . s with w_a drawn per action: some fixed greedy policy.
class Linear final : public DifferentiableModel {
public:
    explicit Linear(Vector w) : w_(std::move(w)) {}
    Index input_dim() const override { return w_.size(); }
    Index output_dim() const override { return 1; }
    void predict_batch(ConstMatrixRef X, MatrixRef Y) const override { Y = w_.transpose() * X; }
    void vjp(ConstVectorRef, ConstVectorRef v, VectorRef out) const override { out = w_ * v[0]; }

private:
    Vector w_;
};

rl::QFunction some_q(Index obs, int actions, unsigned salt) {
    std::vector<std::shared_ptr<const DifferentiableModel>> models;
    for (int a = 0; a < actions; ++a) {
        Vector w(obs);
        for (Index i = 0; i < obs; ++i) w[i] = std::sin(1.7 * static_cast<double>(a * 31 + i * 7 + salt));
        models.push_back(std::make_shared<Linear>(w));
    }
    return rl::QFunction::fixed(std::move(models));
}

void check_same_as_rollout(Environment& env, const rl::QFunction& q, int max_steps) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        INFO("reset seed " << seed);
        const auto rollout = rl::greedy_rollout(env, q, seed, max_steps, 0.0);
        const auto t = rl::greedy_trajectory(env, q, seed, max_steps, 0.0);
        CHECK(t.outcome.steps == rollout.steps);
        CHECK(t.outcome.success == rollout.success);
        CHECK(t.outcome.total_reward == rollout.total_reward);
        REQUIRE(t.steps.size() == static_cast<std::size_t>(rollout.steps));
        CHECK(t.start_info.contains("pose"));
        for (const auto& s : t.steps) CHECK(s.info["pose"].size() == 3);
        if (t.outcome.success) CHECK(std::string(t.end) == "goal");
        if (std::string(t.end) == "max_steps") CHECK(t.outcome.steps == max_steps);
    }
}

}  // namespace

TEST_CASE("a greedy trajectory takes the greedy rollout's steps (simworld, xavier)", "[trajectory]") {
    PluginRegistry registry;
    for (unsigned salt : {0u, 1u, 2u}) {
        auto sim = registry.create_environment("simworld", json::object());
        check_same_as_rollout(*sim, some_q(sim->observation_dim(), sim->action_count(), salt), 60);
        auto xavier = registry.create_environment("xavier", json::object());
        check_same_as_rollout(*xavier, some_q(xavier->observation_dim(), xavier->action_count(), salt), 30);
    }
    // The learner's own cap, shorter than the environment's, ends it as "max_steps".
    auto sim = registry.create_environment("simworld", json::object());
    const auto q = some_q(4, sim->action_count(), 5);
    bool capped = false;
    for (std::uint64_t seed = 1; seed <= 12 && !capped; ++seed)
        capped = std::string(rl::greedy_trajectory(*sim, q, seed, 1, 0.0).end) == "max_steps";
    CHECK(capped);
}

TEST_CASE("simworld and xavier describe their map in reset_info", "[trajectory]") {
    PluginRegistry registry;
    auto sim = registry.create_environment("simworld", {{"obstacle", {{"center", {4, 6}}}}});
    sim->reset(3);
    const json map = sim->reset_info()["map"];
    CHECK(map["bounds"] == json::array({0.0, 0.0, 10.0, 10.0}));
    CHECK(map["robot_radius"] == 0.25);
    REQUIRE(map["circles"].size() == 2);
    CHECK(map["circles"][0]["kind"] == "goal");
    CHECK(map["circles"][0]["center"] == json::array({8.0, 8.0}));
    CHECK(map["circles"][1]["kind"] == "obstacle");
    CHECK(map["circles"][1]["center"] == json::array({4.0, 6.0}));
    CHECK(map["circles"][1]["radius"] == 1.25);

    auto xavier = registry.create_environment(
        "xavier", {{"obstacles", {{"circles", {{{"center", {5, 3}}, {"radius", 0.8}}}},
                                  {"boxes", {{{"min", {2, 0.5}}, {"max", {2.5, 1.0}}}}}}}});
    xavier->reset(4);
    const json room = xavier->reset_info()["map"];
    CHECK(room["bounds"] == json::array({0.0, 0.0, 8.0, 6.0}));
    std::vector<std::string> kinds;
    for (const auto& c : room["circles"]) kinds.push_back(c["kind"].get<std::string>());
    CHECK(kinds == std::vector<std::string>{"obstacle", "goal", "marker"});
    CHECK(room["circles"][0]["center"] == json::array({5.0, 3.0}));
    CHECK(room["circles"][2]["center"] == xavier->reset_info()["marker"]);
    REQUIRE(room["boxes"].size() == 1);
    CHECK(room["boxes"][0]["max"] == json::array({2.5, 1.0}));
}
