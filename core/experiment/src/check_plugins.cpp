// Stage 2 of parse_experiment: the environment and the Q function name
// plugins of the right kind, with parameters their schemas accept.
#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/transition_derivatives.hpp"

namespace ebnn::experiment::stages {

void require_plugin(PluginRegistry& registry, const std::string& name, PluginKind kind, const std::string& context) {
    const PluginInfo* info = nullptr;
    try {
        info = &registry.info(name);
    } catch (const PluginError& e) {
        throw PluginError(context + ": " + e.what());
    }
    if (info->kind != kind)
        throw PluginError(context + ": plugin '" + name + "' is an " + to_string(info->kind) + ", but an " +
                          to_string(kind) + " is needed here");
}

void check_environment(ExperimentPlan& plan, MergedConfig& merged, PluginRegistry& registry) {
    auto& block = merged.base["environment"];
    PluginChoice& env = plan.environment;
    env.plugin = block["plugin"].get<std::string>();
    env.params_at = plan.label + ": /environment/params";
    require_plugin(registry, env.plugin, PluginKind::environment, plan.label + ": /environment/plugin");
    env.params = registry.resolve_params(env.plugin, block["params"], env.params_at);
    block["params"] = env.params;
    for (auto& v : merged.variants) v.config["environment"]["params"] = env.params;
    const auto probe = registry.create_environment(env.plugin, env.params, env.params_at);
    plan.observation_dim = probe->observation_dim();
    plan.action_count = probe->action_count();
    if (plan.observation_dim < 1 || plan.action_count < 1)
        throw DimensionError(env.params_at + ": environment '" + env.plugin + "' has " +
                             std::to_string(plan.observation_dim) + " observations and " +
                             std::to_string(plan.action_count) +
                             " actions; Q-learning needs at least one of each");
    // The slope oracle (diagnostics, oracle arbitration) needs the environment's true derivatives.
    if (transition_derivatives_of(*probe)) return;
    const std::string none = "environment '" + env.plugin + "' offers no true transition derivatives";
    if (merged.base["diagnostics"]["slopes"].get<bool>())
        throw ConfigError(plan.label + ": /diagnostics/slopes: " + none + ", which slope diagnostics need");
    for (const auto& v : merged.variants)
        if (v.config["arbitration"]["policy"] == "oracle")
            throw ConfigError(v.at("arbitration") + "/policy: " + none + ", which the oracle needs");
}

void check_q_function(VariantPlan& plan, MergedVariant& variant, PluginRegistry& registry) {
    auto& block = variant.config["q_function"];
    PluginChoice& q = plan.q_function;
    q.plugin = block["plugin"].get<std::string>();
    q.params_at = variant.at("q_function") + "/params";
    require_plugin(registry, q.plugin, PluginKind::approximator, variant.at("q_function") + "/plugin");
    q.params = registry.resolve_params(q.plugin, block["params"], q.params_at);
    block["params"] = q.params;
}

}  // namespace ebnn::experiment::stages
