// The environment checker: a table of named checks over explicit fixtures
// (environment_fixtures.hpp), run in table order.
#include "ebnn/environment_conformance.hpp"

#include "conformance_support.hpp"
#include "ebnn/registry.hpp"
#include "environment_checks.hpp"
#include "environment_fixtures.hpp"

namespace ebnn {

namespace {

using namespace conformance;
using F = EnvironmentFixtures;

const std::vector<NamedCheck<F>>& environment_checks() {
    // Checks of a working environment ask for its shape first: a plugin that
    // builds none is reported as skipped there.
    static const std::vector<NamedCheck<F>> table = concat(plugin_checks<F>(), {
        {"construction", [](F& f) { return check_env_construction(f.factory()); }},
        {"reset determinism",
         [](F& f) {
             f.require_environment();
             return check_reset_determinism(f.factory(), f.plan());
         }},
        {"reset seed sensitivity",
         [](F& f) {
             f.require_environment();
             return check_reset_seed_sensitivity(f.factory(), f.plan());
         }},
        {"observations", [](F& f) { return check_observations(f.factory(), f.shape(), f.plan()); }},
        {"invalid actions refused",
         [](F& f) { return check_invalid_actions_refused(f.factory(), f.shape(), f.plan()); }},
        {"terminated/truncated semantics", [](F& f) { return check_end_flags(f.factory(), f.shape(), f.plan()); }},
        {"step cap",
         [](F& f) {
             f.require_environment();
             return check_step_cap(f.factory(), f.plan());
         }},
        {"step after the end", [](F& f) { return check_step_after_end(f.factory(), f.shape(), f.plan()); }},
        {"thread independence",
         [](F& f) {
             f.require_environment();
             return check_thread_independence(f.factory(), f.plan(), f.options());
         }},
    });
    return table;
}

}  // namespace

const std::vector<std::string>& environment_check_names() {
    static const std::vector<std::string> names = check_names(environment_checks());
    return names;
}

ConformanceReport check_environment_plugin(PluginRegistry& registry, const std::string& name_or_path,
                                           const EnvironmentConformanceOptions& options) {
    require_known_checks(options.only, environment_check_names(), "environment");
    ConformanceReport report;
    const PluginUnderTest plugin{registry, open_plugin(registry, name_or_path, PluginKind::environment, report)};
    const nlohmann::json resolved = resolve_params(plugin, options.params);
    EnvironmentFixtures fixtures(plugin, resolved, options);
    run_checks(report, environment_checks(), fixtures, options.only);
    return report;
}

}  // namespace ebnn
