// Stage 5 of parse_experiment: every plugin object a run of a variant
// builds, built once here with the run's specs (for the first seed), so
// that what only a plugin's factory refuses is refused before any work,
// naming its block. A saved domain theory is loaded in full.
#include "config_stages.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::experiment::stages {

void build_plugin_objects(const ExperimentPlan& plan, const VariantPlan& variant, PluginRegistry& registry) {
    const std::uint64_t first_seed = plan.seeds.front();
    const PluginChoice& q = variant.q_function;
    for (int a = 0; a < plan.action_count; ++a)
        registry.create_approximator(q.plugin, q_function_spec(q, plan.observation_dim, a, first_seed), q.params_at);
    const DomainTheoryPlan& dt = variant.domain_theory;
    if (dt.source == DomainTheoryPlan::Source::saved) {
        load_domain_theory(dt.saved_dir, registry, plan.domain_theory_fit(), dt.path_at);
    } else if (dt.source == DomainTheoryPlan::Source::trained) {
        const DomainTheorySettings s = dt.for_run(first_seed);
        for (int a = 0; a < plan.action_count; ++a)
            registry.create_approximator(s.plugin, action_model_spec(s, plan.observation_dim, a), dt.params_at);
    }
}

}  // namespace ebnn::experiment::stages
