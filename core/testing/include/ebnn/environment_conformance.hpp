#pragma once
// The checks every environment plugin must pass (Gymnasium's check_env is
// the model), as a library function so that `ebnn check-plugin` and the test
// suite run the same code. Reported like the approximator checks.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/conformance.hpp"

namespace ebnn {

class PluginRegistry;

struct EnvironmentConformanceOptions {
    /// The params block (validated against the plugin's schema, defaults filled).
    nlohmann::json params = nlohmann::json::object();
    std::uint64_t seed = 20260613;
    /// Episodes with random actions per check.
    int episodes = 8;
    /// Steps after which a rollout is cut by the checker (episodes of
    /// environments without a cap may be longer).
    int max_rollout_steps = 500;
    /// The cap the step-cap check sets through the "max_steps" parameter.
    int step_cap = 3;
    /// Threads of the thread-independence check, and the minimum time they run.
    int threads = 4;
    double race_seconds = 0.3;
    /// Run only the checks of these names (environment_check_names()), in
    /// their usual order; empty: all. An unknown name is a ConfigError.
    std::vector<std::string> only;
};

/// Run every check on environment plugin `name_or_path` (a plugin name on
/// the registry's search path, or a path to an ebnn-<name>.so). A plugin that
/// cannot be loaded or is not an environment is a PluginError, params that do
/// not validate a ConfigError.
ConformanceReport check_environment_plugin(PluginRegistry& registry, const std::string& name_or_path,
                                           const EnvironmentConformanceOptions& options = {});

/// The names of the environment checks in the order they run.
const std::vector<std::string>& environment_check_names();

}  // namespace ebnn
