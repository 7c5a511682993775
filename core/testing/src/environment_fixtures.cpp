#include "environment_fixtures.hpp"

#include <algorithm>
#include <utility>

#include <fmt/format.h>

#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::conformance {

Trajectory rollout(Environment& env, const Episode& episode, int max_steps) {
    Trajectory t;
    t.start = env.reset(episode.seed);
    t.start_info = env.reset_info().dump();
    Rng actions(episode.action_seed);
    const auto n = static_cast<std::uint64_t>(env.action_count());
    for (int k = 0; k < max_steps && !t.ended(); ++k) {
        const int a = static_cast<int>(actions.below(n));
        StepResult r = env.step(a);
        t.actions.push_back(a);
        t.steps.push_back({std::move(r.observation), r.reward, r.terminated, r.truncated});
    }
    return t;
}

std::string difference(const Trajectory& a, const Trajectory& b) {
    if (!identical(a.start, b.start)) return "the start observations differ";
    if (a.start_info != b.start_info) return "reset_info() differs: " + a.start_info + " vs " + b.start_info;
    const std::size_t n = std::min(a.steps.size(), b.steps.size());
    for (std::size_t k = 0; k < n; ++k) {
        const Step &x = a.steps[k], &y = b.steps[k];
        if (!identical(x.observation, y.observation) ||
            !identical(Vector::Constant(1, x.reward), Vector::Constant(1, y.reward)) ||
            x.terminated != y.terminated || x.truncated != y.truncated)
            return fmt::format("step {} differs", k + 1);
    }
    if (a.steps.size() != b.steps.size())
        return fmt::format("one episode took {} steps, the other {}", a.steps.size(), b.steps.size());
    return "";
}

std::string describe(const Episode& e) { return fmt::format("reset seed {}", e.seed); }

EnvironmentFactory::EnvironmentFactory(PluginUnderTest plugin, nlohmann::json resolved_params, int step_cap)
    : plugin_(std::move(plugin)), resolved_(std::move(resolved_params)), cap_(std::max(1, step_cap)) {}

std::shared_ptr<Environment> EnvironmentFactory::make() const {
    require(!resolved_.is_null(), "skipped: parameters did not resolve");
    return plugin_.registry.create_environment(plugin_.ref, resolved_, "check-plugin");
}

bool EnvironmentFactory::has_cap() const {
    return !resolved_.is_null() && resolved_.contains("max_steps") && resolved_["max_steps"].is_number_integer();
}

std::shared_ptr<Environment> EnvironmentFactory::make_capped() const {
    require(!resolved_.is_null(), "skipped: parameters did not resolve");
    nlohmann::json params = resolved_;
    params["max_steps"] = cap_;
    return plugin_.registry.create_environment(plugin_.ref, params, "check-plugin");
}

EnvironmentShape build_shape(const EnvironmentFactory& factory) {
    auto env = factory.make();
    const EnvironmentShape shape{env->observation_dim(), env->action_count()};
    require(shape.observation_dim > 0, fmt::format("observation_dim() is {}", shape.observation_dim));
    require(shape.actions > 0, fmt::format("action_count() is {}", shape.actions));
    return shape;
}

EpisodePlan make_episode_plan(const EnvironmentConformanceOptions& options) {
    EpisodePlan plan{{}, std::max(1, options.max_rollout_steps)};
    for (int i = 0; i < std::max(2, options.episodes); ++i)
        plan.episodes.push_back({derive_seed(options.seed, fmt::format("conformance/env/{}", i)),
                                 derive_seed(options.seed, fmt::format("conformance/actions/{}", i))});
    return plan;
}

EnvironmentFixtures::EnvironmentFixtures(PluginUnderTest plugin, const nlohmann::json& resolved_params,
                                         const EnvironmentConformanceOptions& options)
    : plugin_(plugin),
      options_(options),
      factory_(plugin, resolved_params, options.step_cap),
      plan_(make_episode_plan(options)) {}

void EnvironmentFixtures::create_with(const nlohmann::json& params) const {
    plugin_.registry.create_environment(plugin_.ref, params, "check-plugin");
}

const EnvironmentShape& EnvironmentFixtures::shape() {
    if (!shape_ && !shape_failed_) {
        try {
            shape_ = build_shape(factory_);
        } catch (const std::exception&) {
            shape_failed_ = true;  // "construction" says why
        }
    }
    require(shape_.has_value(), "skipped: no environment (see construction)");
    return *shape_;
}

}  // namespace ebnn::conformance
