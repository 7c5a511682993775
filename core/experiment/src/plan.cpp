#include "ebnn/experiment/plan.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "ebnn/random.hpp"

namespace ebnn::experiment {

DomainTheorySettings DomainTheoryPlan::for_run(std::uint64_t run_seed) const {
    DomainTheorySettings s = training;
    s.seed = derive_seed(run_seed, "domain_theory");
    return s;
}

bool ExperimentPlan::trains_domain_theories() const {
    return std::any_of(variants.begin(), variants.end(), [](const VariantPlan& v) {
        return v.domain_theory.source == DomainTheoryPlan::Source::trained;
    });
}

DomainTheoryExpectation ExperimentPlan::domain_theory_fit() const {
    return {environment.plugin, environment.params, observation_dim, action_count};
}

DomainTheoryExpectation ExperimentPlan::domain_theory_fit(const DomainTheoryPlan& dt) const {
    DomainTheoryExpectation fit = domain_theory_fit();
    if (!dt.trained_in.is_null()) fit.env_params = dt.trained_in;
    else if (dt.transfer) fit.env_params = nullptr;  // null: the parameters are not compared
    return fit;
}

ApproximatorSpec q_function_spec(const PluginChoice& q_function, Index observation_dim, int action,
                                 std::uint64_t run_seed) {
    ApproximatorSpec spec;
    spec.input_dim = observation_dim;
    spec.output_dim = 1;
    spec.params = q_function.params;
    spec.seed = derive_seed(derive_seed(run_seed, "init"), fmt::format("q/{}", action));
    return spec;
}

}  // namespace ebnn::experiment
