// Stage 5 of parse_experiment: every plugin object a run of a variant
// builds, built once here with the run's specs (for the first seed), so
// that what only a plugin's factory refuses is refused before any work,
// naming its block. A saved domain theory is loaded in full.
#include <string>

#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::experiment::stages {

namespace {

/// An approximator of `plugin` built for `spec`; one that maps other sizes
/// would fail the run later (the Q function or the chain of Eq. 7 checks them).
void build_approximator(PluginRegistry& registry, const std::string& plugin, const ApproximatorSpec& spec,
                        const std::string& params_at) {
    const auto made = registry.create_approximator(plugin, spec, params_at);
    if (made->input_dim() != spec.input_dim || made->output_dim() != spec.output_dim)
        throw DimensionError(params_at + ": plugin '" + plugin + "' made an approximator that maps " +
                             std::to_string(made->input_dim()) + " -> " + std::to_string(made->output_dim()) +
                             " when asked for " + std::to_string(spec.input_dim) + " -> " +
                             std::to_string(spec.output_dim));
}

}  // namespace

void build_plugin_objects(const ExperimentPlan& plan, const VariantPlan& variant, PluginRegistry& registry) {
    const std::uint64_t first_seed = plan.seeds.front();
    const PluginChoice& q = variant.q_function;
    for (int a = 0; a < plan.action_count; ++a)
        build_approximator(registry, q.plugin, q_function_spec(q, plan.observation_dim, a, first_seed), q.params_at);
    const DomainTheoryPlan& dt = variant.domain_theory;
    if (dt.source == DomainTheoryPlan::Source::saved) {
        load_domain_theory(dt.saved_dir, registry, plan.domain_theory_fit(dt), dt.path_at);
    } else if (dt.source == DomainTheoryPlan::Source::trained) {
        const DomainTheorySettings s = dt.for_run(first_seed);
        for (int a = 0; a < plan.action_count; ++a)
            build_approximator(registry, s.plugin, action_model_spec(s, plan.observation_dim, a), dt.params_at);
    }
}

}  // namespace ebnn::experiment::stages
