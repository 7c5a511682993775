// The approximator checker: a table of named checks over explicit fixtures
// (approximator_fixtures.hpp), run in table order.
#include "ebnn/conformance.hpp"

#include "approximator_checks.hpp"
#include "approximator_fixtures.hpp"
#include "conformance_support.hpp"
#include "ebnn/registry.hpp"

namespace ebnn {

namespace {

using namespace conformance;
using F = ApproximatorFixtures;

const std::vector<NamedCheck<F>>& approximator_checks() {
    static const std::vector<NamedCheck<F>> table = concat(plugin_checks<F>(), {
        {"construction", [](F& f) { return check_construction(f.factory(), f.problem()); }},
        {"value fit", [](F& f) { return check_value_fit(f.reference_fit(), f.problem(), f.options()); }},
        {"fit determinism",
         [](F& f) { return check_fit_determinism(f.reference(), f.factory(), f.problem()); }},
        {"jacobian vs finite differences",
         [](F& f) { return check_jacobian_vs_finite_differences(f.reference(), f.problem(), f.options()); }},
        {"vjp vs jacobian", [](F& f) { return check_vjp_vs_jacobian(f.reference(), f.problem(), f.options()); }},
        {"predict_and_vjp vs parts",
         [](F& f) { return check_predict_and_vjp_vs_parts(f.reference(), f.problem(), f.options()); }},
        {"predict_batch vs predict_one",
         [](F& f) { return check_predict_batch_vs_predict_one(f.reference(), f.problem(), f.options()); }},
        {"batched derivatives vs per example",
         [](F& f) { return check_batched_derivatives(f.reference(), f.problem(), f.options()); }},
        {"no allocation in const methods", [](F& f) { return check_no_allocation(f.reference(), f.problem()); }},
        {"slope fit", [](F& f) { return check_slope_fit(f.reference(), f.factory(), f.problem(), f.options()); }},
        {"save/load round trip",
         [](F& f) {
             const Approximator& reference = f.reference();
             return check_save_load_round_trip(reference, f.factory(), f.files(), f.problem());
         }},
        {"refit after load",
         [](F& f) {
             f.reference();  // a plugin whose models do not build and fit has nothing to refit
             return check_refit_after_load(f.factory(), f.files(), f.problem());
         }},
        {"corrupt model file refused",
         [](F& f) {
             const Approximator& reference = f.reference();
             return check_corrupt_file_refused(reference, f.factory(), f.files());
         }},
        {"truncated payload refused",
         [](F& f) { return check_truncated_payload_refused(f.reference(), f.factory(), f.problem()); }},
        {"trailing bytes refused",
         [](F& f) { return check_trailing_bytes_refused(f.reference(), f.factory(), f.problem()); }},
        {"NaN in training data refused", [](F& f) { return check_nan_refused(f.factory(), f.problem()); }},
        {"wrong-sized data refused", [](F& f) { return check_wrong_size_refused(f.factory(), f.problem()); }},
        {"thread safety", [](F& f) { return check_thread_safety(f.reference(), f.problem(), f.options()); }},
    });
    return table;
}

}  // namespace

const std::vector<std::string>& conformance_check_names() {
    static const std::vector<std::string> names = check_names(approximator_checks());
    return names;
}

ConformanceReport check_approximator_plugin(PluginRegistry& registry, const std::string& name_or_path,
                                            const ConformanceOptions& options) {
    require_known_checks(options.only, conformance_check_names(), "approximator");
    ConformanceReport report;
    // A plugin that is missing, not an approximator, or given params that do
    // not validate is one error (PluginError, ConfigError), not a report.
    const PluginUnderTest plugin{registry, open_plugin(registry, name_or_path, PluginKind::approximator, report)};
    const nlohmann::json resolved = resolve_params(plugin, options.params);
    ApproximatorFixtures fixtures(plugin, report.resolved_name, resolved, options);
    run_checks(report, approximator_checks(), fixtures, options.only);
    return report;
}

}  // namespace ebnn
