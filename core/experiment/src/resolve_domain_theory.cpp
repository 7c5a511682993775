// Stage 4 of parse_experiment: where each variant's action models come
// from. A saved domain theory must fit the environment (its manifest and
// model headers are read); a trained one's plugin, parameters and counts
// must check; one of another world (transfer, trained_in) is used only by
// request. Variants without one (induction) are not looked at.
#include <string>

#include <fmt/format.h>

#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::experiment::stages {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void resolve_saved(DomainTheoryPlan& plan, json& block, const ExperimentPlan& experiment, const fs::path& base_dir,
                   PluginRegistry& registry) {
    const fs::path path = block["path"].get<std::string>();
    plan.source = DomainTheoryPlan::Source::saved;
    plan.saved_dir = fs::absolute(path.is_absolute() ? path : base_dir / path).lexically_normal();
    const json manifest =
        read_domain_theory_manifest(plan.saved_dir, experiment.domain_theory_fit(plan), plan.path_at);
    block["path"] = plan.saved_dir.string();
    // The record names the world the models come from, as trained_in.
    if (plan.transfer && plan.trained_in.is_null())
        block["trained_in"] = manifest["environment"].value("params", json::object());
    const auto saved_plugin = manifest.at("approximator").at("plugin").get<std::string>();
    require_plugin(registry, saved_plugin, PluginKind::approximator, plan.path_at);
}

void resolve_trained(DomainTheoryPlan& plan, MergedVariant& variant, const ExperimentPlan& experiment,
                     PluginRegistry& registry) {
    json& block = variant.config["domain_theory"];
    DomainTheorySettings& s = plan.training;
    plan.source = DomainTheoryPlan::Source::trained;
    s.env_plugin = experiment.environment.plugin;
    s.env_params = plan.trained_in.is_null() ? experiment.environment.params : plan.trained_in;
    s.plugin = block["plugin"].get<std::string>();
    require_plugin(registry, s.plugin, PluginKind::approximator, variant.at("domain_theory") + "/plugin");
    s.params = registry.resolve_params(s.plugin, block["params"], plan.params_at);
    block["params"] = s.params;
    const auto count = [&](const char* key) { return checked_count<int>(block[key], variant.at("domain_theory", key)); };
    s.examples_per_action = count("examples_per_action");
    s.test_examples_per_action = count("test_examples_per_action");
    s.walk_length = count("walk_length");
    s.payoff_scale = block["payoff_scale"].get<double>();
}

/// transfer and trained_in: the world of the action models, of the
/// experiment's plugin and sizes; another world than the experiment's only
/// with transfer.
void resolve_transfer(DomainTheoryPlan& plan, MergedVariant& variant, const ExperimentPlan& experiment,
                      PluginRegistry& registry) {
    json& block = variant.config["domain_theory"];
    plan.transfer = block["transfer"].get<bool>();
    const bool saved = !block["path"].get<std::string>().empty();
    if (!block.contains("trained_in")) {
        if (plan.transfer && !saved)
            throw ConfigError(variant.at("domain_theory", "transfer") +
                              ": nothing to transfer: name the world to train the action models in "
                              "(trained_in) or a saved domain theory (path)");
        return;
    }
    const std::string at = variant.at("domain_theory", "trained_in");
    const PluginChoice& env = experiment.environment;
    plan.trained_in = registry.resolve_params(env.plugin, block["trained_in"], at);
    block["trained_in"] = plan.trained_in;
    const auto world = registry.create_environment(env.plugin, plan.trained_in, at);
    if (world->observation_dim() != experiment.observation_dim || world->action_count() != experiment.action_count)
        throw DimensionError(fmt::format("{}: that world has {} observations and {} actions, the experiment's {} "
                                         "and {}; its action models cannot be used here",
                                         at, world->observation_dim(), world->action_count(),
                                         experiment.observation_dim, experiment.action_count));
    if (!plan.transfer && plan.trained_in != env.params)
        throw ConfigError(at + ": names other environment parameters than the experiment's:" +
                          param_differences(plan.trained_in, env.params) +
                          "\n  (action models of another world are used only by request: \"transfer\": true "
                          "in the domain_theory block)");
}

}  // namespace

void resolve_domain_theory(VariantPlan& plan, MergedVariant& variant, const ExperimentPlan& experiment,
                           const fs::path& base_dir, PluginRegistry& registry) {
    if (plan.arbitration.policy == ArbitrationSettings::Policy::induction) return;
    DomainTheoryPlan& dt = plan.domain_theory;
    dt.path_at = variant.at("domain_theory") + "/path";
    dt.params_at = variant.at("domain_theory") + "/params";
    resolve_transfer(dt, variant, experiment, registry);
    if (!variant.config["domain_theory"]["path"].get<std::string>().empty())
        resolve_saved(dt, variant.config["domain_theory"], experiment, base_dir, registry);
    else
        resolve_trained(dt, variant, experiment, registry);
}

void check_cache_dir(const ExperimentPlan& plan) {
    if (plan.cache_dir.empty() || !plan.trains_domain_theories()) return;
    // The folder, or the nearest of its parents that exists, must be a
    // folder; the run makes the rest (and checks again: the disk may change).
    std::error_code error;
    for (fs::path p = fs::absolute(plan.cache_dir, error); !p.empty(); p = p.parent_path()) {
        if (fs::exists(p, error)) {
            if (fs::is_directory(p, error)) return;
            throw ConfigError(plan.label + ": /domain_theory/cache_dir: cannot use " + plan.cache_dir.string() +
                              " as the domain-theory cache folder: " + p.string() + " is not a folder");
        }
        if (p == p.parent_path()) return;
    }
}

}  // namespace ebnn::experiment::stages
