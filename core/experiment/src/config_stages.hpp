#pragma once
// The stages of parse_experiment (config.hpp), in the order it runs them,
// each stage over every variant before the next. Each fills in its part of
// the plan and resolves its part of the record (the JSON written as
// config.resolved.json): plugin parameters with their defaults, absolute
// domain-theory paths.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/plugin.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment::stages {

/// A variant as the merge leaves it.
struct MergedVariant {
    std::string name;
    /// The base with the variant's blocks merged in, defaults filled,
    /// validated; later stages resolve plugin params and paths in it.
    nlohmann::json config;
    /// The variant's own entry of "variants" (an empty object for the base).
    nlohmann::json overrides = nlohmann::json::object();
    /// JSON path of the block each top-level key came from.
    std::map<std::string, std::string> origin;
    /// "<label>: " + the JSON path of setting `key` of block `block`: the
    /// variant's entry if it sets that key, else the base block
    /// ("exp.json: /variants/1/learner/q_bounds" or "exp.json: /learner/q_bounds").
    std::string at(const std::string& block, const std::string& key) const;
    /// "<label>: " + the JSON path of block `block` ("exp.json: /variants/1/q_function").
    std::string at(const std::string& block) const;
    std::string label;
};

struct MergedConfig {
    nlohmann::json base;  ///< defaults filled in; no "variants"
    std::vector<MergedVariant> variants;
};

// 1. merge: schema, defaults, variants merged into the base, their names.
MergedConfig merge(const nlohmann::json& document, const std::string& label);
/// Name, seeds, threads and the cache folder, from the merged base.
void read_experiment_settings(ExperimentPlan& plan, const nlohmann::json& base);

// 2. check plugins and settings.
void require_plugin(PluginRegistry& registry, const std::string& name, PluginKind kind, const std::string& context);
/// The environment: resolved into the base and every variant, probed for its sizes.
void check_environment(ExperimentPlan& plan, MergedConfig& merged, PluginRegistry& registry);
void check_q_function(VariantPlan& plan, MergedVariant& variant, PluginRegistry& registry);
/// Learner, exploration, replay, arbitration and evaluation settings, typed
/// and checked (q_bounds, counts).
void read_settings(VariantPlan& plan, const MergedVariant& variant);

// 3. check conditions: names, parameters, sizes of every test world.
void check_conditions(VariantPlan& plan, MergedVariant& variant, const ExperimentPlan& experiment,
                      PluginRegistry& registry);

// 4. resolve domain theory: a saved one fits the environment, a trained
// one's plugin, parameters and counts check.
void resolve_domain_theory(VariantPlan& plan, MergedVariant& variant, const ExperimentPlan& experiment,
                           const std::filesystem::path& base_dir, PluginRegistry& registry);
/// A cache folder set in the config can be one (or made), if some variant trains.
void check_cache_dir(const ExperimentPlan& plan);

// 5. build once every plugin object a run of `variant` builds, with the
// run's specs for the first seed, so that what only a plugin's factory
// refuses (a parameter combination, a size that does not fit the world) is
// refused now, naming its block, not mid-run.
void build_plugin_objects(const ExperimentPlan& plan, const VariantPlan& variant, PluginRegistry& registry);

/// config.resolved.json: the base, and each variant's resolved blocks.
nlohmann::json resolved_record(const MergedConfig& merged);

}  // namespace ebnn::experiment::stages
