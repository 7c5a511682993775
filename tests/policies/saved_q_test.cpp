// Saved policies (`ebnn run --save-q`): every unit's final Q is written to
// its run folder, reloads as the same function, and its greedy policy gives
// the run's own final test results again, exactly, in the training world
// and in every test condition (nearest and mlp Q). A corrupt model file, a
// missing Q, an unknown variant or seed and a bad conditions file are
// refused, naming what is wrong; --resume keeps the saved Qs of kept units.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/experiment/saved_run.hpp"
#include "ebnn/files.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using namespace ebnn::experiment;
using Catch::Matchers::Contains;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Two variants (nearest Q with LOB*, mlp Q by induction), three seeds, a
// few episodes, one test condition: seconds.
json small_config() {
    return json::parse(R"({
      "name": "saved-q",
      "environment": {"plugin": "simworld"},
      "domain_theory": {"plugin": "mlp", "params": {"hidden": [6], "epochs": 5},
                        "examples_per_action": 60, "test_examples_per_action": 20},
      "q_function": {"plugin": "nearest", "params": {"neighbors": 3}},
      "arbitration": {"policy": "lob*", "delta_max": 0.05},
      "learner": {"episodes": 4, "slope_clip": 1000},
      "evaluation": {"test_starts": 8,
                     "conditions": [{"name": "moved goal", "params": {"goal": {"center": [2, 8]}}}]},
      "seeds": [1, 2, 3],
      "variants": [
        {"name": "EBNN"},
        {"name": "induction mlp", "arbitration": {"policy": "induction"},
         "q_function": {"plugin": "mlp", "params": {"hidden": [5], "epochs": 20}}}
      ]
    })");
}

// small_config() with other seeds and episodes.
json smaller(std::vector<int> seeds, int episodes) {
    json config = small_config();
    config["seeds"] = seeds;
    config["learner"]["episodes"] = episodes;
    return config;
}

// Runs `config` into dir/run (saving Qs), with its domain-theory cache in dir.
void run_into(const test::TempDir& dir, const json& config, bool save_q,
              ExistingRun existing = ExistingRun::refuse) {
    PluginRegistry registry;
    const auto plan = parse_experiment(config, "exp.json", dir.path(), registry);
    RunOptions options;
    options.out_dir = dir / "run";
    options.existing = existing;
    options.save_q = save_q;
    options.threads = 2;
    run_experiment(plan, registry, options);
}

// The model files of a saved Q (an action never fitted has none).
std::vector<fs::path> model_files(const fs::path& q) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(q))
        if (e.path().extension() == ".model") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    FAIL("no error");
    return {};
}

}  // namespace

TEST_CASE("a saved Q gives the run's own final test results again, exactly, in every world", "[saved-q]") {
    test::TempDir dir;
    run_into(dir, small_config(), true);
    PluginRegistry registry;
    const auto run = open_saved_run(dir / "run", registry);
    REQUIRE(run.units.size() == 6);
    int compared = 0;
    for (const auto& unit : run.units) {
        INFO("unit " << unit.id());
        REQUIRE(has_saved_q(saved_q_dir(run.dir, unit.id())));
        const auto saved = load_unit_q(run, unit, registry);
        CHECK(saved.plugin == unit.variant->q_function.plugin);
        const auto worlds = worlds_of(run.plan, *unit.variant);
        REQUIRE(worlds.size() == 2);
        for (const auto& world : worlds) {
            const auto recorded = recorded_result(run, unit, world.name);
            REQUIRE(recorded);
            const auto again = evaluate_saved_q(saved.q, *unit.variant, unit.seed, world, 0, registry);
            CHECK(again.success_rate == recorded->success_rate);
            CHECK(again.mean_steps == recorded->mean_steps);
            ++compared;
        }
    }
    CHECK(compared == 12);
}

TEST_CASE("fewer test starts are the first of the run's", "[saved-q]") {
    test::TempDir dir;
    json config = small_config();
    config["seeds"] = {1};
    config["variants"] = json::array({json{{"name", "EBNN"}}});
    run_into(dir, config, true);
    PluginRegistry registry;
    const auto run = open_saved_run(dir / "run", registry);
    const auto& unit = run.units.front();
    const auto saved = load_unit_q(run, unit, registry);
    const auto eight = test_starts(8, unit.seed);
    CHECK(test_starts(3, unit.seed) == std::vector<std::uint64_t>(eight.begin(), eight.begin() + 3));
    const auto world = worlds_of(run.plan, *unit.variant).front();
    const auto e = evaluate_saved_q(saved.q, *unit.variant, unit.seed, world, 3, registry);
    const auto env = registry.create_environment("simworld", world.environment.params);
    const auto first3 = rl::evaluate_greedy(*env, saved.q, {eight.begin(), eight.begin() + 3},
                                            unit.variant->learner.max_steps, unit.variant->learner.success_reward);
    CHECK(e.success_rate == first3.success_rate);
    CHECK(e.mean_steps == first3.mean_steps);
}

TEST_CASE("a corrupt, missing or foreign saved Q is refused, naming the file", "[saved-q]") {
    test::TempDir dir;
    json config = small_config();
    config["seeds"] = {1};
    run_into(dir, config, true);
    PluginRegistry registry;
    const auto run = open_saved_run(dir / "run", registry);
    const auto& unit = run.units.front();
    const fs::path q = saved_q_dir(run.dir, unit.id());

    SECTION("a flipped byte in a model file") {
        const fs::path model = model_files(q).front();
        std::string bytes = ebnn::read_file(model);
        bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
        std::ofstream(model, std::ios::binary) << bytes;
        const auto what = error_of([&] { load_unit_q(run, unit, registry); });
        CHECK_THAT(what, Contains(model.filename().string()));
    }
    SECTION("a truncated model file") {
        const fs::path model = model_files(q).back();
        const std::string bytes = ebnn::read_file(model);
        std::ofstream(model, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
        CHECK_THROWS_AS(load_unit_q(run, unit, registry), ModelFileError);
    }
    SECTION("no manifest") {
        fs::remove(q / "manifest.json");
        const auto what = error_of([&] { load_unit_q(run, unit, registry); });
        CHECK_THAT(what, Contains("has no saved Q") && Contains("--save-q"));
    }
    SECTION("a manifest of another unit") {
        json m = json::parse(ebnn::read_file(q / "manifest.json"));
        m["seed"] = 99;
        std::ofstream(q / "manifest.json") << m.dump();
        CHECK_THAT(error_of([&] { load_unit_q(run, unit, registry); }), Contains("not of unit"));
    }
    SECTION("a manifest of other sizes") {
        json m = json::parse(ebnn::read_file(q / "manifest.json"));
        m["action_count"] = 3;
        std::ofstream(q / "manifest.json") << m.dump();
        CHECK_THAT(error_of([&] { load_unit_q(run, unit, registry); }), Contains("with 3 actions"));
    }
    SECTION("a manifest that is not one") {
        std::ofstream(q / "manifest.json") << R"({"format": 1})";
        CHECK_THAT(error_of([&] { load_unit_q(run, unit, registry); }), Contains("not the manifest of a saved Q"));
    }
}

TEST_CASE("an unknown variant or seed, or a folder that is not a run, is refused naming what there is",
          "[saved-q]") {
    test::TempDir dir;
    const json config = smaller({1, 2}, 1);
    run_into(dir, config, false);
    PluginRegistry registry;
    const auto run = open_saved_run(dir / "run", registry);
    CHECK(select_units(run, "", std::nullopt).size() == 4);
    CHECK(select_units(run, "EBNN", std::nullopt).size() == 2);
    CHECK(select_units(run, "EBNN", 2).size() == 1);
    CHECK_THAT(error_of([&] { select_units(run, "ebnn", std::nullopt); }),
               Contains("no variant 'ebnn'") && Contains("'EBNN', 'induction mlp'"));
    CHECK_THAT(error_of([&] { select_units(run, "", 7); }), Contains("no seed 7") && Contains("seeds: 1, 2"));
    // Without --save-q there is nothing to load.
    CHECK_THAT(error_of([&] { load_unit_q(run, run.units.front(), registry); }), Contains("has no saved Q"));
    CHECK_THAT(error_of([&] { open_saved_run(dir.path(), registry); }), Contains("not a run folder"));
    CHECK_THAT(error_of([&] { open_saved_run(dir / "nothing", registry); }), Contains("not a run folder"));
}

TEST_CASE("a conditions file is validated by its schema and the environment plugin", "[saved-q]") {
    test::TempDir dir;
    const json config = smaller({1}, 1);
    run_into(dir, config, false);
    PluginRegistry registry;
    const auto run = open_saved_run(dir / "run", registry);
    const auto read = [&](const json& doc) {
        const auto file = test::write_json(dir / "conditions.json", doc);
        return read_conditions_file(file, run.plan, registry);
    };
    const auto worlds = read({{"conditions", {{{"name", "far goal"}, {"params", {{"goal", {{"center", {9, 1}}}}}}}}}});
    REQUIRE(worlds.size() == 1);
    CHECK(worlds[0].environment.params["goal"]["center"] == json::array({9, 1}));
    CHECK_THAT(error_of([&] { read({{"conditions", json::array()}, {"extra", 1}}); }), Contains("conditions.json"));
    CHECK_THAT(error_of([&] { read({{"conditions", {{{"name", "x"}, {"params", {{"goal", 3}}}}}}}); }),
               Contains("conditions.json: /conditions/0/params"));
    CHECK_THAT(error_of([&] { read({{"conditions", {{{"name", "training"}, {"params", json::object()}}}}}); }),
               Contains("/conditions/0/name: 'training'"));
    CHECK_THAT(error_of([&] {
                   read({{"conditions",
                          {{{"name", "a"}, {"params", json::object()}}, {{"name", "a"}, {"params", json::object()}}}}});
               }),
               Contains("/conditions/1/name: condition name 'a' is used twice"));
    CHECK_THAT(error_of([&] { find_world(worlds, "nope"); }), Contains("no condition 'nope'") && Contains("'far goal'"));
}

TEST_CASE("a resumed run keeps the saved Qs of kept units and saves those missing by running their units again",
          "[saved-q]") {
    test::TempDir dir;
    json config = smaller({1, 2}, 2);
    config["variants"] = json::array({json{{"name", "EBNN"}}});
    run_into(dir, config, true);
    const fs::path kept = saved_q_dir(dir / "run", "ebnn-seed1");
    const fs::path lost = saved_q_dir(dir / "run", "ebnn-seed2");
    const std::string kept_manifest = ebnn::read_file(kept / "manifest.json");
    const std::string episodes = ebnn::read_file(dir / "run" / "episodes.csv");
    const fs::path kept_model = model_files(kept).front();
    const auto kept_time = fs::last_write_time(kept_model);
    fs::remove_all(lost);
    run_into(dir, config, true, ExistingRun::resume);
    CHECK(fs::last_write_time(kept_model) == kept_time);  // not written again
    CHECK(ebnn::read_file(kept / "manifest.json") == kept_manifest);
    CHECK(has_saved_q(lost));
    CHECK(ebnn::read_file(dir / "run" / "episodes.csv") == episodes);
}
