// Hostile experiment configs: constraints only code knows (factories, value
// relations), counts too large for the code, negative seeds and variant
// names that map to one results file. `ebnn run --check` refuses exactly
// what a run refuses, a run refuses it before writing anything, and every
// message names the file and the JSON path of the block.
#include <catch2/catch.hpp>

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using nlohmann::json;

namespace {

// A small valid experiment: simworld, nearest Q, a tiny mlp domain theory
// (cached inside the scratch folder), one seed, one episode.
json quick_config() {
    return {{"environment", {{"plugin", "simworld"}}},
            {"domain_theory",
             {{"plugin", "mlp"},
              {"params", {{"hidden", {4}}, {"epochs", 2}}},
              {"examples_per_action", 20},
              {"test_examples_per_action", 20},
              {"cache_dir", "cache"}}},
            {"q_function", {{"plugin", "nearest"}}},
            {"learner", {{"episodes", 1}}},
            {"seeds", {1}}};
}

// `ebnn run exp.json` (with `extra` arguments) in a fresh folder holding
// only exp.json and the setup's files; the outcome, and whether the folder
// still holds only them.
struct Refusal {
    Outcome outcome;
    bool nothing_written = false;
};

struct Setup {
    std::vector<std::string> global;            ///< options before "run"
    std::map<std::string, std::string> files;  ///< more files in the folder
};

Refusal run_config(const json& config, std::vector<std::string> extra = {}, const Setup& setup = {}) {
    ScratchDir dir("config");
    write_file(dir / "exp.json", config.dump(2));
    for (const auto& [name, text] : setup.files) write_file(dir / name, text);
    const auto before = snapshot(dir.path);
    std::vector<std::string> args = setup.global;
    for (const char* arg : {"run", "exp.json", "--quiet", "--out", "out"}) args.push_back(arg);
    args.insert(args.end(), extra.begin(), extra.end());
    Refusal r;
    r.outcome = run(ebnn_program(), args, dir.path);
    r.nothing_written = snapshot(dir.path) == before;
    return r;
}

// Both `ebnn run --check` and `ebnn run` refuse `config` with exit code 2,
// a message naming exp.json and the JSON path `path` (and `also`), and
// write nothing.
void check_refused(const json& config, const std::string& path, const std::string& also = "",
                   const Setup& setup = {}) {
    for (const bool check_only : {true, false}) {
        INFO((check_only ? "ebnn run --check" : "ebnn run"));
        const auto r =
            run_config(config, check_only ? std::vector<std::string>{"--check"} : std::vector<std::string>{}, setup);
        INFO("exit " << r.outcome.exit_code << "; stderr: " << r.outcome.err);
        CHECK(r.outcome.exit_code == 2);
        CHECK_THAT(r.outcome.err, StartsWith("ebnn: error: exp.json: "));
        // Checks in code put the path first, schema violations list it below.
        CHECK_THAT(r.outcome.err, (Contains("exp.json: " + path) || Contains("  at " + path)) && Contains(also));
        CHECK(r.outcome.out.find("valid") == std::string::npos);
        CHECK(r.nothing_written);
    }
}

json with_variants(json config, json second) {
    second["name"] = "second";
    config["variants"] = {{{"name", "first"}}, second};
    return config;
}

}  // namespace

TEST_CASE("a valid config passes --check, which writes nothing", "[config]") {
    const auto r = run_config(quick_config(), {"--check"});
    INFO(r.outcome.err);
    CHECK(r.outcome.exit_code == 0);
    CHECK_THAT(r.outcome.out, Contains("exp.json: valid"));
    CHECK(r.nothing_written);
}

TEST_CASE("q_bounds [100, -100] is refused up front, naming the variant's block", "[config]") {
    check_refused(with_variants(quick_config(), {{"learner", {{"q_bounds", {100, -100}}}}}),
                  "/variants/1/learner/q_bounds", "lo < hi");
    // Set in the base, it is the base's path, even for a variant that
    // overrides other learner settings.
    auto config = with_variants(quick_config(), {{"learner", {{"gamma", 0.8}}}});
    config["learner"]["q_bounds"] = {5, 5};
    check_refused(config, "/learner/q_bounds");
}

TEST_CASE("a parameter the Q plugin's factory refuses is refused up front", "[config]") {
    // nearest wants one input_scale entry per observation; simworld has 4.
    check_refused(
        with_variants(quick_config(),
                      {{"q_function", {{"plugin", "nearest"}, {"params", {{"input_scale", {1, 2}}}}}}}),
        "/variants/1/q_function/params", "input_scale");
}

TEST_CASE("a parameter the domain theory's plugin's factory refuses is refused up front", "[config]") {
    // Action models map 4 observations to 5 outputs: input_scale needs 4 entries.
    check_refused(with_variants(quick_config(), {{"domain_theory",
                                                  {{"plugin", "nearest"}, {"params", {{"input_scale", {1, 2}}}}}}}),
                  "/variants/1/domain_theory/params", "input_scale");
}

TEST_CASE("a start region with min > max is refused, in the training world and in a test world", "[config]") {
    auto config = quick_config();
    config["environment"]["params"]["start_region"] = {{"x", {4, 1}}};
    check_refused(config, "/environment/params", "start_region/x");
    config = with_variants(
        quick_config(),
        {{"evaluation", {{"conditions", {{{"name", "moved"}, {"params", {{"start_region", {{"x", {4, 1}}}}}}}}}}}});
    check_refused(config, "/variants/1/evaluation/conditions/0/params", "start_region/x");
}

TEST_CASE("counts larger than the code can hold are refused, not wrapped", "[config]") {
    auto config = quick_config();
    config["learner"]["episodes"] = 4294967297LL;  // 2^32 + 1: was run as 1 episode
    check_refused(config, "/learner/episodes", "maximum");
    config["learner"]["episodes"] = 1000000000000LL;  // 10^12: was printed as -727379968
    check_refused(config, "/learner/episodes", "maximum");
    config = quick_config();
    config["evaluation"] = {{"test_starts", 3000000000LL}};  // was success over zero starts
    check_refused(config, "/evaluation/test_starts", "maximum");
    config = quick_config();
    config["learner"]["max_steps"] = 4294967396LL;
    check_refused(config, "/learner/max_steps", "maximum");
    config = quick_config();
    config["environment"]["params"]["max_steps"] = 4294967297LL;  // a plugin's count
    check_refused(config, "/environment/params", "max_steps");
}

TEST_CASE("negative or too large seeds in a config are refused", "[config]") {
    auto config = quick_config();
    config["seeds"] = {1, -1};
    check_refused(config, "/seeds/1");
    config["seeds"] = json::array({18446744073709551615ULL});  // not {json(x)}: clang makes that x itself
    check_refused(config, "/seeds/0");
}

TEST_CASE("a --seeds value that is not a seed is refused instead of wrapped", "[config]") {
    for (const std::string seeds : {"-1", "1,-1", "18446744073709551616", "0x10", "1.5"}) {
        INFO("--seeds " << seeds);
        const auto r = run_config(quick_config(), {"--seeds", seeds});
        INFO("exit " << r.outcome.exit_code << "; stderr: " << r.outcome.err);
        CHECK(r.outcome.exit_code == 2);
        CHECK_THAT(r.outcome.err, StartsWith("ebnn: error: --seeds: "));
        CHECK(r.nothing_written);
    }
}

TEST_CASE("train-domain-theory --seed refuses a negative seed", "[config]") {
    ScratchDir dir("config-dt-seed");
    write_file(dir / "exp.json", quick_config().dump(2));
    const auto before = snapshot(dir.path);
    const auto outcome = run(ebnn_program(), {"train-domain-theory", "exp.json", "--out", "dt", "--seed", "-1"}, dir.path);
    INFO("exit " << outcome.exit_code << "; stderr: " << outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: --seed: "));
    CHECK(snapshot(dir.path) == before);
}

TEST_CASE("variant names that map to one results file are refused, naming both", "[config]") {
    auto config = quick_config();
    config["variants"] = {{{"name", "A b"}}, {{"name", "a-B"}, {"arbitration", {{"policy", "induction"}}}}};
    check_refused(config, "/variants/1/name", "'A b'");
    const auto r = run_config(config, {"--check"});
    CHECK_THAT(r.outcome.err, Contains("'a-B'") && Contains("/variants/0/name") && Contains("a-b-seed"));
}

// Constraints that used to surface only mid-run, after the run record was
// written, and without a JSON path: the plan checks them now.
TEST_CASE("an environment without actions is refused up front, naming its params", "[config]") {
    auto config = quick_config();
    config["environment"] = {{"plugin", "sdk-faulty-env"}, {"params", {{"defect", "no_actions"}}}};
    check_refused(config, "/environment/params", "0 actions", {{"--plugin-path", test_plugin_dir().string()}, {}});
}

TEST_CASE("a domain-theory cache folder that is a file is refused up front, naming cache_dir", "[config]") {
    // Only when some variant trains a domain theory: induction needs no cache.
    check_refused(quick_config(), "/domain_theory/cache_dir", "is not a folder", {{}, {{"cache", "a file"}}});
    auto below_a_file = quick_config();
    below_a_file["domain_theory"]["cache_dir"] = "cache/domain-theories";
    check_refused(below_a_file, "/domain_theory/cache_dir", "is not a folder", {{}, {{"cache", "a file"}}});
    auto induction = quick_config();
    induction["arbitration"] = {{"policy", "induction"}};
    const auto r = run_config(induction, {"--check"}, {{}, {{"cache", "a file"}}});
    INFO(r.outcome.err);
    CHECK(r.outcome.exit_code == 0);
}

TEST_CASE("train-domain-theory refuses a variant that has no domain theory, naming its arbitration", "[config]") {
    ScratchDir dir("config-dt-induction");
    write_file(dir / "exp.json", with_variants(quick_config(), {{"arbitration", {{"policy", "induction"}}}}).dump(2));
    const auto before = snapshot(dir.path);
    const auto outcome =
        run(ebnn_program(), {"train-domain-theory", "exp.json", "--out", "dt", "--variant", "second"}, dir.path);
    INFO("exit " << outcome.exit_code << "; stderr: " << outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: exp.json: /variants/1/arbitration/policy: "));
    CHECK(snapshot(dir.path) == before);
}

TEST_CASE("a variant's own domain-theory cache_dir, which a run would ignore, is refused", "[config]") {
    check_refused(with_variants(quick_config(), {{"domain_theory", {{"cache_dir", "elsewhere"}}}}),
                  "/variants/1/domain_theory/cache_dir", "one folder for the whole experiment");
}
