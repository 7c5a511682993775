// Run folders: one run per folder (refused, resumed or overwritten), each
// unit's files complete on their own and read back exactly, a status and
// provenance, and a resolved config that reruns to the same results.
#include <fstream>
#include <sstream>

#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/run_folder.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/experiment/thread_scheduler.hpp"
#include "ebnn/registry.hpp"
#include "rl_test_support.hpp"

using namespace ebnn;
using nlohmann::json;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

json toy_config(int episodes = 3) {
    return {{"environment", {{"plugin", "toy-env"}}},
            {"domain_theory", {{"plugin", "toy-linear"}, {"examples_per_action", 20}, {"test_examples_per_action", 20}}},
            {"q_function", {{"plugin", "toy-linear"}}},
            {"learner", {{"episodes", episodes}, {"max_steps", 8}, {"exploration", {{"epsilon", 0.5}}}}},
            {"seeds", {3, 4}},
            {"evaluation", {{"test_starts", 4}, {"conditions", {{{"name", "same"}, {"params", json::object()}}}}}},
            {"variants", {{{"name", "ebnn"}}, {{"name", "induction"}, {"arbitration", {{"policy", "induction"}}}}}}};
}

std::string read(const fs::path& file) {
    std::ifstream in(file);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Toy {
    test::TempDir dir;
    PluginRegistry registry{{EBNN_TEST_PLUGIN_DIR}};
    experiment::ExperimentPlan plan;
    explicit Toy(const json& config = toy_config())
        : plan(experiment::load_experiment(test::write_json(dir / "exp.json", config), registry)) {}

    experiment::ExperimentResult run(const fs::path& out, experiment::ExistingRun existing = experiment::ExistingRun::refuse,
                                     experiment::RunOptions options = {}) {
        options.out_dir = out;
        options.existing = existing;
        return experiment::run_experiment(plan, registry, options);
    }
};

// Every file of a run folder that must not depend on how the run went.
const char* const kResultFiles[] = {"config.resolved.json", "versions.json", "seeds.json", "episodes.csv",
                                    "conditions.csv", "runs/ebnn-seed3.csv", "runs/ebnn-seed3.json",
                                    "runs/induction-seed4.csv", "runs/induction-seed4.json", "diagnostics.csv",
                                    "runs/ebnn-seed3.diagnostics.csv"};

json without_seconds(json j) {
    if (j.is_object()) {
        j.erase("seconds");
        for (auto& [key, value] : j.items()) value = without_seconds(value);
    } else if (j.is_array()) {
        for (auto& value : j) value = without_seconds(value);
    }
    return j;
}

}  // namespace

TEST_CASE("a unit's files read back as the result that was written, to the bit") {
    Toy toy;
    const auto result = toy.run(toy.dir / "out");
    const auto units = experiment::units_of(toy.plan, toy.plan.seeds);
    REQUIRE(units.size() == result.runs.size());
    for (std::size_t i = 0; i < units.size(); ++i) {
        const auto back = experiment::read_unit(toy.dir / "out", units[i]);
        REQUIRE(back);
        const auto& r = result.runs[i];
        CHECK(back->variant == r.variant);
        CHECK(back->seed == r.seed);
        CHECK(back->seconds == r.seconds);
        CHECK(back->domain_theory_rms == r.domain_theory_rms);
        CHECK(back->domain_theory_dir == r.domain_theory_dir);
        REQUIRE(back->episodes.size() == r.episodes.size());
        for (std::size_t e = 0; e < r.episodes.size(); ++e) {
            CHECK(back->episodes[e].total_reward == r.episodes[e].total_reward);
            CHECK(back->episodes[e].test_success == r.episodes[e].test_success);
            CHECK(back->episodes[e].test_mean_steps == r.episodes[e].test_mean_steps);
            CHECK(back->episodes[e].mean_alpha == r.episodes[e].mean_alpha);
            CHECK(back->episodes[e].seconds == r.episodes[e].seconds);
            CHECK(back->episodes[e].exploration.end == r.episodes[e].exploration.end);
            CHECK(back->episodes[e].exploration.q_spread == r.episodes[e].exploration.q_spread);
            CHECK(back->episodes[e].exploration.tied_fraction == r.episodes[e].exploration.tied_fraction);
        }
        REQUIRE(back->conditions.size() == r.conditions.size());
        CHECK(back->conditions[1].test_success == r.conditions[1].test_success);
    }
    // Nor is one without its diagnostics.
    fs::remove(toy.dir / "out" / "runs" / (units[1].id() + ".diagnostics.csv"));
    CHECK_FALSE(experiment::read_unit(toy.dir / "out", units[1]));
    // A unit without its record is not complete.
    fs::remove(toy.dir / "out" / "runs" / (units[0].id() + ".json"));
    CHECK_FALSE(experiment::read_unit(toy.dir / "out", units[0]));
}

TEST_CASE("an existing run folder is refused without --resume or --overwrite, and left as it was") {
    Toy toy;
    toy.run(toy.dir / "out");
    const std::string summary = read(toy.dir / "out" / "summary.json");
    CHECK_THROWS_WITH(toy.run(toy.dir / "out"), Contains("out: the run folder exists; pass --resume") &&
                                                    Contains("--overwrite"));
    CHECK(read(toy.dir / "out" / "summary.json") == summary);
    // An empty folder (made by hand for the run) is fine.
    fs::create_directories(toy.dir / "empty");
    CHECK_NOTHROW(toy.run(toy.dir / "empty"));
}

TEST_CASE("status.json says complete with every unit, provenance.json records the invocation") {
    Toy toy;
    experiment::RunOptions options;
    options.command_line = {"ebnn", "run", "exp.json"};
    options.threads = 2;
    toy.run(toy.dir / "out", experiment::ExistingRun::refuse, options);
    const json status = json::parse(read(toy.dir / "out" / "status.json"));
    CHECK(status["state"] == "complete");
    CHECK(status["units"] == 4);
    CHECK(status["done"] == 4);
    CHECK(status["done_units"][0] == "ebnn-seed3");
    const json provenance = json::parse(read(toy.dir / "out" / "provenance.json"));
    REQUIRE(provenance["invocations"].size() == 1);
    const json& inv = provenance["invocations"][0];
    CHECK(inv["command_line"] == json({"ebnn", "run", "exp.json"}));
    CHECK(inv["threads"] == 2);
    CHECK(inv["ranks"] == 1);
    for (const char* key : {"date", "host", "ebnn", "plugin_api", "plugins", "build"}) CHECK(inv.contains(key));
    CHECK(inv["build"].contains("commit"));
    CHECK(inv["build"].contains("dirty"));
    CHECK(inv["plugins"][0]["name"] == "toy-env");
}

TEST_CASE("the build commit and its dirty flag come from the version baked in at build time") {
    CHECK(experiment::build_commit("0.1.0+g8259cb1a2b3c").commit == "8259cb1a2b3c");
    CHECK_FALSE(experiment::build_commit("0.1.0+g8259cb1a2b3c").dirty);
    CHECK(experiment::build_commit("0.1.0+g8259cb1a2b3c.dirty").commit == "8259cb1a2b3c");
    CHECK(experiment::build_commit("0.1.0+g8259cb1a2b3c.dirty").dirty);
    CHECK(experiment::build_commit("0.1.0+v0.1-3-g8259cb1a2b3c").commit == "8259cb1a2b3c");
    CHECK(experiment::build_commit("0.1.0").commit.empty());
}

TEST_CASE("ebnn run --resume keeps finished units (not recomputed) and ends with the same result files") {
    Toy toy;
    toy.run(toy.dir / "whole");
    toy.run(toy.dir / "cut");
    // Cut the run: two units lose their record (as if killed before it was
    // written), the results of the whole run are gone, the status says running.
    for (const char* unit : {"ebnn-seed4", "induction-seed3"}) fs::remove(toy.dir / "cut" / "runs" / (std::string(unit) + ".json"));
    for (const char* file : {"episodes.csv", "conditions.csv", "summary.json", "timings.csv"}) fs::remove(toy.dir / "cut" / file);
    const std::string kept_time = read(toy.dir / "cut" / "runs" / "ebnn-seed3.time.json");
    std::size_t ran = 0, kept = 0;
    experiment::RunOptions options;
    options.on_start = [&](std::size_t, std::size_t k, long long) { kept = k; };
    options.on_unit = [&](const experiment::RunResult&, std::size_t, std::size_t) { ++ran; };
    const auto resumed = toy.run(toy.dir / "cut", experiment::ExistingRun::resume, options);
    CHECK(kept == 2);
    CHECK(ran == 2);
    CHECK(read(toy.dir / "cut" / "runs" / "ebnn-seed3.time.json") == kept_time);  // not run again
    for (const char* file : kResultFiles) {
        INFO(file);
        CHECK(read(toy.dir / "cut" / file) == read(toy.dir / "whole" / file));
    }
    CHECK(without_seconds(json::parse(read(toy.dir / "cut" / "summary.json"))) ==
          without_seconds(json::parse(read(toy.dir / "whole" / "summary.json"))));
    CHECK(json::parse(read(toy.dir / "cut" / "status.json"))["state"] == "complete");
    CHECK(json::parse(read(toy.dir / "cut" / "provenance.json"))["invocations"].size() == 2);
}

TEST_CASE("ebnn run --resume refuses a run of another config, naming what differs") {
    Toy toy;
    toy.run(toy.dir / "out");
    Toy other(toy_config(2));
    CHECK_THROWS_WITH(other.run(toy.dir / "out", experiment::ExistingRun::resume),
                      Contains("cannot resume") && Contains("/learner/episodes: 3 there, 2 now"));
    // More seeds: json::diff names the array's end ("/seeds/-"); the message names the array and both values.
    json more_seeds = toy_config();
    more_seeds["seeds"] = {3, 4, 5};
    Toy longer(more_seeds);
    CHECK_THROWS_WITH(longer.run(toy.dir / "out", experiment::ExistingRun::resume),
                      Contains("at /seeds: [3,4] there, [3,4,5] now"));
    // Only the thread count may differ.
    experiment::RunOptions options;
    options.threads = 2;
    CHECK_NOTHROW(toy.run(toy.dir / "out", experiment::ExistingRun::resume, options));
    // A folder without a run in it is not resumed.
    fs::create_directories(toy.dir / "notes");
    test::write_json(toy.dir / "notes" / "x.json", json::object());
    CHECK_THROWS_WITH(toy.run(toy.dir / "notes", experiment::ExistingRun::resume), Contains("no config.resolved.json"));
}

TEST_CASE("ebnn run --overwrite replaces the old run whole, and only when the new one is complete") {
    Toy toy;
    toy.run(toy.dir / "out");
    json fewer = toy_config();
    fewer["seeds"] = {3};
    Toy other(fewer);
    // While the new run runs, the old one is still in place, whole.
    bool old_was_there = false;
    experiment::RunOptions options;
    options.on_unit = [&](const experiment::RunResult&, std::size_t, std::size_t) {
        old_was_there = fs::exists(toy.dir / "out" / "runs" / "ebnn-seed4.json") &&
                        fs::exists(toy.dir / "out" / "summary.json");
    };
    other.run(toy.dir / "out", experiment::ExistingRun::overwrite, options);
    CHECK(old_was_there);
    CHECK_FALSE(fs::exists(toy.dir / "out" / "runs" / "ebnn-seed4.csv"));  // no file of the old run is left
    CHECK(fs::exists(toy.dir / "out" / "runs" / "ebnn-seed3.csv"));
    CHECK_FALSE(fs::exists(toy.dir / "out.overwrite"));
    CHECK(json::parse(read(toy.dir / "out" / "config.resolved.json"))["seeds"] == json({3}));
    // A folder that holds no run is not replaced.
    fs::create_directories(toy.dir / "notes");
    test::write_json(toy.dir / "notes" / "x.json", json::object());
    CHECK_THROWS_WITH(toy.run(toy.dir / "notes", experiment::ExistingRun::overwrite), Contains("holds no run"));
    CHECK(fs::exists(toy.dir / "notes" / "x.json"));
}

TEST_CASE("a failed run leaves status.json saying failed, with the error") {
    Toy toy;
    experiment::RunOptions options;
    options.on_unit = [](const experiment::RunResult&, std::size_t, std::size_t) { throw Error("stop here"); };
    CHECK_THROWS_WITH(toy.run(toy.dir / "out", experiment::ExistingRun::refuse, options), Contains("stop here"));
    const json status = json::parse(read(toy.dir / "out" / "status.json"));
    CHECK(status["state"] == "failed");
    CHECK_THAT(status["error"].get<std::string>(), Contains("stop here"));
}

TEST_CASE("wall-clock times are only in timings.csv and the *.time.json files") {
    Toy toy;
    toy.run(toy.dir / "out");
    CHECK_THAT(read(toy.dir / "out" / "timings.csv"), Catch::StartsWith("variant,seed,episode,seconds\n\"ebnn\",3,1,"));
    CHECK_THAT(read(toy.dir / "out" / "episodes.csv"), !Contains("seconds"));
    CHECK_THAT(read(toy.dir / "out" / "runs" / "ebnn-seed3.csv"), !Contains("seconds"));
    CHECK_THAT(read(toy.dir / "out" / "runs" / "ebnn-seed3.json"), !Contains("seconds"));
}

TEST_CASE("config.resolved.json is a config: running it repeats the run") {
    Toy toy;
    toy.run(toy.dir / "first");
    const auto again = experiment::load_experiment(toy.dir / "first" / "config.resolved.json", toy.registry);
    experiment::RunOptions options;
    options.out_dir = toy.dir / "again";
    experiment::run_experiment(again, toy.registry, options);
    for (const char* file : kResultFiles) {
        INFO(file);
        CHECK(read(toy.dir / "again" / file) == read(toy.dir / "first" / file));
    }
}

TEST_CASE("the runner hands its units to the scheduler it is given") {
    struct Counting final : experiment::UnitScheduler {
        experiment::ThreadScheduler threads{1};
        std::vector<std::size_t> seen;
        void run(const std::vector<std::size_t>& units, const std::function<void(std::size_t)>& run_unit) override {
            seen = units;
            threads.run(units, run_unit);
        }
        bool leader() const override { return true; }
        void barrier() override {}
        int processes() const override { return 1; }
    } scheduler;
    Toy toy;
    experiment::RunOptions options;
    options.scheduler = &scheduler;
    const auto result = toy.run(toy.dir / "out", experiment::ExistingRun::refuse, options);
    CHECK(scheduler.seen.size() == 4);
    CHECK(result.runs.size() == 4);
    // Longest first: the EBNN variant's units (domain theory) before induction's.
    CHECK(scheduler.seen[0] < 2);
    CHECK(scheduler.seen[1] < 2);
}

TEST_CASE("the summary counts each run's goals, crashes and time-outs and the runs that never reached the goal") {
    Toy toy;
    const auto result = toy.run(toy.dir / "out");
    const std::string diagnostics = read(toy.dir / "out" / "diagnostics.csv");
    CHECK_THAT(diagnostics, Catch::StartsWith("variant,seed,episode,end,q_spread,tied_fraction\n"));
    for (const auto& v : result.summary["variants"]) {
        int no_goal = 0;
        for (const auto& r : v["per_run"]) {
            CHECK(r["goals"].get<int>() + r["crashes"].get<int>() + r["timeouts"].get<int>() == 3);
            no_goal += r["first_goal_episode"].is_null() ? 1 : 0;
            CHECK(r["first_goal_episode"].is_null() == (r["goals"] == 0));
            CHECK(r.contains("mean_q_spread"));
            CHECK(r.contains("mean_tied_fraction"));
        }
        CHECK(v["statistics"]["never_reach_goal"] == no_goal);
    }
    // The first episode acts on a Q fitted to nothing (0 everywhere): every visited state is a tie.
    for (const auto& run : result.runs) CHECK(run.episodes.front().exploration.tied_fraction == 1.0);
}
