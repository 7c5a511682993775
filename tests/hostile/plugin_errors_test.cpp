// A plugin's exception is reported, never a crash: errors thrown by a
// plugin's factory or by its objects reach the host's error line intact.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "hostile.hpp"

using namespace ebnn::hostile;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// `global` goes before the subcommand (e.g. --plugin-path DIR).
Outcome run_plugin_config(const ScratchDir& dir, const nlohmann::json& config, std::vector<std::string> global = {}) {
    write_file(dir / "exp.json", config.dump(2));
    std::vector<std::string> args = global;
    for (std::string arg : {"run", "exp.json", "--quiet", "--out"}) args.push_back(arg);
    args.push_back((dir / "out").string());
    return run(ebnn_program(), args, dir.path);
}

}  // namespace

TEST_CASE("an ebnn::ConfigError from an approximator plugin's factory is reported, not a crash") {
    ScratchDir dir("factory-error");
    auto config = small_experiment();
    config["q_function"]["params"]["input_scale"] = {1, 2};  // the world has 4 observations
    const auto outcome = run_plugin_config(dir, config);
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
    CHECK_THAT(outcome.err, Contains("input_scale"));
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("an ebnn::ConfigError from an environment plugin's factory is reported, not a crash") {
    ScratchDir dir("env-factory-error");
    auto config = small_experiment();
    config["environment"]["params"]["start_region"] = {{"x", {4, 1}}};  // min > max
    const auto outcome = run_plugin_config(dir, config);
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: "));
    CHECK_THAT(outcome.err, Contains("start_region"));
}

TEST_CASE("an ebnn::Error thrown by a plugin object during a run is reported intact") {
    ScratchDir dir("fit-error");
    auto config = small_experiment();
    config["q_function"] = {{"plugin", "throwing"}, {"params", {{"fit_throws", true}}}};
    const auto outcome = run_plugin_config(dir, config, {"--plugin-path", test_plugin_dir().string()});
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: ") && Contains("throwing: loss became NaN in epoch 3"));
}

TEST_CASE("a factory that throws an int is reported, naming the plugin, not an abort") {
    ScratchDir dir("factory-int");
    auto config = small_experiment();
    config["q_function"] = {{"plugin", "throwing"}, {"params", {{"factory_throws", "int"}}}};
    const auto outcome = run_plugin_config(dir, config, {"--plugin-path", test_plugin_dir().string()});
    INFO(outcome.err);
    CHECK(outcome.exit_code == 2);
    CHECK_THAT(outcome.err, StartsWith("ebnn: error: exp.json: ") && Contains("plugin 'throwing'") &&
                                Contains("not a std::exception"));
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
}

TEST_CASE("a plugin built with another ABI is refused by the program, naming the difference") {
    ScratchDir dir("abi");
    const auto outcome =
        run(ebnn_program(), {"--plugin-path", test_plugin_dir().string(), "check-plugin", "abi-mismatch"}, dir.path);
    INFO(outcome.out + outcome.err);
    CHECK(outcome.exit_code != 0);
    CHECK(outcome.exit_code < 128);
    CHECK_THAT(outcome.out + outcome.err, Contains("EIGEN_MAX_ALIGN_BYTES: plugin 64"));
}
