// The simworld worlds beyond the paper's (environments/simworld/worlds/):
// each is solvable (the hand-written heading policy reaches the goal from
// most starts) and not trivial (a random policy almost never does), and the
// configs that name them (examples/transfer/, examples/paper/configs/worlds/)
// use them as they are written there.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "ebnn/json_schema.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "environment_test_support.hpp"
#include "simworld/policies.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const fs::path kWorlds = fs::path(EBNN_SOURCE_DIR) / "environments" / "simworld" / "worlds";
const std::vector<std::string> kWorldNames = {"moved-goal", "new-obstacle", "moved-goal-new-obstacle",
                                              "top-goal-side-obstacle"};
const std::vector<std::string> kTransferWorlds = {"moved-goal", "new-obstacle", "moved-goal-new-obstacle"};
// The worlds Figs. 13 and 15 are repeated in (examples/paper/worlds.md).
const std::vector<std::string> kFig15Worlds = {"moved-goal-new-obstacle", "top-goal-side-obstacle"};

using ebnn::test::registry;

struct Outcome {
    int goals = 0;
    long goal_steps = 0;
};

/// Episodes from the starts reset(0 .. episodes-1) draws, with the heading
/// policy (heading = true) or a uniformly random one.
Outcome run_policy(const json& raw, int episodes, bool heading) {
    const json p = registry().resolve_params("simworld", raw, "world");
    const auto env = registry().create_environment("simworld", raw);
    std::vector<double> turns;
    for (const auto& deg : p["turn_angles_deg"]) turns.push_back(deg.get<double>() * std::numbers::pi / 180.0);
    const double scale = p["distance_scale"].is_string() ? p["arena_size"].get<double>() * std::numbers::sqrt2
                                                         : p["distance_scale"].get<double>();
    const double clearance = p["obstacle"]["radius"].get<double>() + p["robot_radius"].get<double>() + 0.3;
    Outcome out;
    for (int s = 0; s < episodes; ++s) {
        ebnn::Rng rng(ebnn::derive_seed(static_cast<std::uint64_t>(s), "probe-policy"));
        ebnn::Vector o = env->reset(static_cast<std::uint64_t>(s));
        for (int t = 1;; ++t) {
            const int a = heading ? ebnn::simworld::heading_policy(o, turns, scale, clearance)
                                  : ebnn::simworld::random_policy(rng, env->action_count());
            const auto r = env->step(a);
            o = r.observation;
            if (!(r.terminated || r.truncated)) continue;
            if (r.info["event"] == "goal") ++out.goals, out.goal_steps += t;
            break;
        }
    }
    return out;
}

}  // namespace

TEST_CASE("simworld worlds: the heading policy solves each, a random policy does not") {
    const int episodes = 300;
    for (const auto& name : kWorldNames) {
        INFO("world " << name);
        const json raw = ebnn::load_json_file(kWorlds / (name + ".json"));
        const Outcome heading = run_policy(raw, episodes, true);
        const Outcome random = run_policy(raw, episodes, false);
        // simworld-probe 1000 <world>.json gives the numbers quoted in examples/transfer/README.md.
        CHECK(heading.goals > episodes * 9 / 10);
        CHECK(random.goals < episodes / 10);
        const double mean_steps = static_cast<double>(heading.goal_steps) / std::max(1, heading.goals);
        CHECK(mean_steps > 5.0);
        CHECK(mean_steps < 40.0);
    }
}

TEST_CASE("simworld worlds: the transfer configs run in the worlds as written") {
    const fs::path configs = fs::path(EBNN_SOURCE_DIR) / "examples" / "transfer" / "configs";
    int checked = 0;
    for (const auto& name : kTransferWorlds) {
        const fs::path config = configs / (name + ".json");
        if (!fs::exists(config)) continue;
        INFO("config " << config.string());
        const json c = ebnn::load_json_file(config);
        CHECK(c["environment"]["params"] == ebnn::load_json_file(kWorlds / (name + ".json")));
        ++checked;
    }
    CHECK(checked == static_cast<int>(kTransferWorlds.size()));
}

TEST_CASE("simworld worlds: the Fig. 15 world configs are fig15.json in the world, with the tuned baseline as shipped") {
    const fs::path paper = fs::path(EBNN_SOURCE_DIR) / "examples" / "paper" / "configs";
    const json fig15 = ebnn::load_json_file(paper / "fig15.json");
    for (const auto& name : kFig15Worlds) {
        const fs::path path = paper / "worlds" / ("fig15-" + name + ".json");
        INFO("config " << path.string());
        const json c = ebnn::load_json_file(path);
        CHECK(c["environment"]["params"] == ebnn::load_json_file(kWorlds / (name + ".json")));
        // fig15.json's variants verbatim: the tuned induction is the one chosen in the paper's world, not retuned.
        CHECK(c["variants"] == fig15["variants"]);
        CHECK(c["variants"][1]["name"] == "induction (tuned)");
        for (const char* key : {"domain_theory", "q_function", "arbitration", "learner", "evaluation"})
            CHECK(c[key] == fig15[key]);
        CHECK(c["summary"]["baseline"] == "induction");
        REQUIRE(c["seeds"].size() == 30);
        for (int i = 0; i < 30; ++i) CHECK(c["seeds"][static_cast<std::size_t>(i)] == 31 + i);
    }
}

TEST_CASE("simworld worlds: the designed world differs from the paper's and from moved-goal-new-obstacle everywhere") {
    const json defaults = registry().resolve_params("simworld", json::object(), "paper");
    const json other = registry().resolve_params("simworld", ebnn::load_json_file(kWorlds / "moved-goal-new-obstacle.json"), "b");
    const json own = registry().resolve_params("simworld", ebnn::load_json_file(kWorlds / "top-goal-side-obstacle.json"), "c");
    for (const char* key : {"goal", "obstacle", "start_region"}) {
        INFO(key);
        CHECK(own[key] != defaults[key]);
        CHECK(own[key] != other[key]);
    }
    CHECK(own["goal"]["center"] != defaults["goal"]["center"]);
    CHECK(own["obstacle"]["center"] != defaults["obstacle"]["center"]);
    CHECK(own["obstacle"]["radius"] != defaults["obstacle"]["radius"]);
    CHECK(own["obstacle"]["center"] != other["obstacle"]["center"]);
    CHECK(own["obstacle"]["radius"] != other["obstacle"]["radius"]);
    CHECK(own["goal"]["center"] != other["goal"]["center"]);
    CHECK(own["start_region"]["x"] != other["start_region"]["x"]);
    CHECK(own["start_region"]["y"] != other["start_region"]["y"]);
}
