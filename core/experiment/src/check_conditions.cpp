// Stage 3 of parse_experiment: every test world of evaluation.conditions
// has a unique name, parameters the environment plugin accepts, and the
// training world's sizes, so that the learned Q can be tested there.
#include <string>

#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::experiment::stages {

namespace {

void check_name(const nlohmann::json& conditions, std::size_t k, const std::string& at) {
    const auto name = conditions[k]["name"].get<std::string>();
    if (name == "training")
        throw ConfigError(at + "/name: 'training' names the training world, which is always reported");
    for (std::size_t j = 0; j < k; ++j)
        if (conditions[j]["name"] == name) throw ConfigError(at + "/name: condition name '" + name + "' is used twice");
}

void check_sizes(const Environment& world, const ExperimentPlan& experiment, const std::string& params_at) {
    if (world.observation_dim() == experiment.observation_dim && world.action_count() == experiment.action_count)
        return;
    throw DimensionError(params_at + ": the test world has " + std::to_string(world.observation_dim()) +
                         " observations and " + std::to_string(world.action_count()) +
                         " actions, but the training world " + std::to_string(experiment.observation_dim) + " and " +
                         std::to_string(experiment.action_count) + "; the learned Q cannot be tested there");
}

}  // namespace

void check_conditions(VariantPlan& plan, MergedVariant& variant, const ExperimentPlan& experiment,
                      PluginRegistry& registry) {
    auto& conditions = variant.config["evaluation"]["conditions"];
    const std::string at = variant.at("evaluation", "conditions") + "/";
    for (std::size_t k = 0; k < conditions.size(); ++k) {
        const std::string cat = at + std::to_string(k);
        check_name(conditions, k, cat);
        TestCondition condition;
        condition.name = conditions[k]["name"].get<std::string>();
        condition.world.plugin = experiment.environment.plugin;
        condition.world.params_at = cat + "/params";
        condition.world.params =
            registry.resolve_params(condition.world.plugin, conditions[k]["params"], condition.world.params_at);
        conditions[k]["params"] = condition.world.params;
        const auto world =
            registry.create_environment(condition.world.plugin, condition.world.params, condition.world.params_at);
        check_sizes(*world, experiment, condition.world.params_at);
        plan.evaluation.conditions.push_back(std::move(condition));
    }
}

}  // namespace ebnn::experiment::stages
