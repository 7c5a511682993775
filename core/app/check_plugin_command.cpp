// `ebnn check-plugin NAME`: the conformance checks every plugin must pass,
// those of its kind (ebnn/conformance.hpp for approximators,
// ebnn/environment_conformance.hpp for environments), as a readable report.
// Exit 0: conforms; 1: checks failed; a plugin that cannot be found or
// loaded, or --params that do not validate, are one error (exit 2).
// --check NAME runs only the named checks: each tests alone what it tests
// in the full run.
#include <iostream>
#include <memory>

#include "command.hpp"
#include "ebnn/conformance.hpp"
#include "ebnn/environment_conformance.hpp"
#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::app {
namespace {

struct CheckPluginArgs {
    std::string plugin;
    std::string params = "{}";
    ConformanceOptions options;
    int episodes = EnvironmentConformanceOptions{}.episodes;
};

nlohmann::json parse_params(const std::string& text) {
    // "@file.json" reads the block from a file.
    const bool from_file = !text.empty() && text.front() == '@';
    const std::string source = from_file ? read_file(text.substr(1)) : text;
    // parse_json: duplicate keys and 1e999 are refused, as in config files.
    const nlohmann::json params = parse_json(source, from_file ? text.substr(1) : std::string("--params"));
    if (!params.is_object()) throw ConfigError("--params must be a JSON object, got " + params.dump());
    return params;
}

const CommandRegistration registration{"check-plugin", [](CLI::App& app, const GlobalOptions& global) {
    auto args = std::make_shared<CheckPluginArgs>();
    auto* cmd = app.add_subcommand("check-plugin",
                                   "Run the conformance checks every plugin of its kind (approximator or "
                                   "environment) must pass");
    cmd->add_option("plugin", args->plugin, "Plugin name (found on the search path) or path to ebnn-<name>.so")
        ->required();
    cmd->add_option("--params", args->params, "Parameter block as JSON, or @FILE (default: {})")
        ->type_name("JSON");
    cmd->add_option("--input-dim", args->options.input_dim, "Input size of the test problems")
        ->capture_default_str()->check(CLI::Range(1, 1000));
    cmd->add_option("--output-dim", args->options.output_dim, "Output size of the test problems")
        ->capture_default_str()->check(CLI::Range(1, 1000));
    cmd->add_option("--seed", args->options.seed, "Seed of the test problems and models")->capture_default_str();
    cmd->add_option("--threads", args->options.threads, "Threads of the thread-safety check")
        ->capture_default_str()->check(CLI::Range(2, 64));
    cmd->add_option("--race-seconds", args->options.race_seconds,
                    "Minimum time the threads of the thread-safety check run")
        ->capture_default_str()->check(CLI::Range(0.0, 600.0));
    cmd->add_option("--episodes", args->episodes, "Environments: episodes with random actions per check")
        ->capture_default_str()->check(CLI::Range(2, 100000));
    cmd->add_option("--slope-examples", args->options.slope_examples, "Examples of the slope-fit check")
        ->capture_default_str()->check(CLI::Range(1, 100000));
    cmd->add_option("--fd-tolerance", args->options.fd_tolerance,
                    "Max scale-aware error of the Jacobian against finite differences")
        ->capture_default_str();
    cmd->add_option("--check", args->options.only,
                    "Run only the check of this name (as the report names it); repeatable")
        ->type_name("NAME");
    return std::function<int()>([args, &global] {
        args->options.params = parse_params(args->params);
        PluginRegistry registry(global.plugin_path);
        // Not found or not loadable: a PluginError naming the folders searched.
        const PluginKind kind = registry.info(args->plugin).kind;
        ConformanceReport report;
        if (kind == PluginKind::environment) {
            EnvironmentConformanceOptions options;
            options.params = args->options.params;
            options.seed = args->options.seed;
            options.threads = args->options.threads;
            options.race_seconds = args->options.race_seconds;
            options.episodes = args->episodes;
            options.only = args->options.only;
            report = check_environment_plugin(registry, args->plugin, options);
        } else {
            report = check_approximator_plugin(registry, args->plugin, args->options);
        }
        std::cout << report.format();
        return report.passed() ? 0 : 1;
    });
}};

}  // namespace
}  // namespace ebnn::app
