#pragma once
// The fixtures of the environment checks: fresh environments of the plugin
// under test, the episodes they are run on, and rollouts. Made from the
// options alone, so a check sees the same fixtures whichever ran before it.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "conformance_support.hpp"
#include "ebnn/environment.hpp"
#include "ebnn/environment_conformance.hpp"

namespace ebnn::conformance {

struct Step {
    Vector observation;
    double reward = 0.0;
    bool terminated = false, truncated = false;
};

/// One episode: the start, then steps with actions from a seeded stream,
/// until it ends or `max_steps` steps were taken.
struct Trajectory {
    Vector start;
    std::string start_info;
    std::vector<int> actions;
    std::vector<Step> steps;
    bool ended() const { return !steps.empty() && (steps.back().terminated || steps.back().truncated); }
};

/// Which episode: the reset seed and the seed of its actions.
struct Episode {
    std::uint64_t seed, action_seed;
};

Trajectory rollout(Environment& env, const Episode& episode, int max_steps);

/// "" if a and b are the same episode bit for bit, else where they differ.
std::string difference(const Trajectory& a, const Trajectory& b);

std::string describe(const Episode& e);

/// What a working environment of the plugin reports.
struct EnvironmentShape {
    Index observation_dim;
    int actions;
};

/// Fresh environments of the plugin under test, from the resolved params.
class EnvironmentFactory {
public:
    /// `resolved_params` null: the params did not resolve, and make() says so.
    EnvironmentFactory(PluginUnderTest plugin, nlohmann::json resolved_params, int step_cap);
    /// A new environment (CheckFailed "skipped: ..." if the params did not resolve).
    std::shared_ptr<Environment> make() const;
    /// true if the plugin has an integer "max_steps" parameter.
    bool has_cap() const;
    /// The step cap the "step cap" check sets through "max_steps".
    int cap() const { return cap_; }
    /// A new environment with "max_steps" set to cap().
    std::shared_ptr<Environment> make_capped() const;

private:
    PluginUnderTest plugin_;
    nlohmann::json resolved_;
    int cap_;
};

/// One environment built and asked its sizes: CheckFailed (the
/// "construction" FAIL detail) unless both are positive.
EnvironmentShape build_shape(const EnvironmentFactory& factory);

/// The episodes and the rollout length the checks use.
struct EpisodePlan {
    std::vector<Episode> episodes;
    int max_steps;
};

EpisodePlan make_episode_plan(const EnvironmentConformanceOptions& options);

/// Every fixture of the environment checks; the shape of a working
/// environment is measured on first use (the same whichever check asks).
class EnvironmentFixtures {
public:
    EnvironmentFixtures(PluginUnderTest plugin, const nlohmann::json& resolved_params,
                        const EnvironmentConformanceOptions& options);

    const EnvironmentConformanceOptions& options() const { return options_; }
    const PluginUnderTest& plugin() const { return plugin_; }
    /// Creates an environment with these params, unresolved (for "bad parameters refused").
    void create_with(const nlohmann::json& params) const;
    const EnvironmentFactory& factory() const { return factory_; }
    const EpisodePlan& plan() const { return plan_; }
    /// CheckFailed "skipped: ..." unless the plugin builds a working environment.
    const EnvironmentShape& shape();
    /// The same precondition for a check that builds its own environments
    /// and needs no shape: skipped unless the plugin builds a working one.
    void require_environment() { shape(); }

private:
    PluginUnderTest plugin_;
    const EnvironmentConformanceOptions& options_;
    EnvironmentFactory factory_;
    EpisodePlan plan_;
    std::optional<EnvironmentShape> shape_;
    bool shape_failed_ = false;
};

}  // namespace ebnn::conformance
