#pragma once
// The environment checks, one function each: every check runs its episodes
// on environments it builds itself, from the factory. Each returns the PASS
// detail or throws (CheckFailed: the FAIL detail).
#include <string>

#include "environment_fixtures.hpp"

namespace ebnn::conformance {

std::string check_env_construction(const EnvironmentFactory& factory);
std::string check_reset_determinism(const EnvironmentFactory& factory, const EpisodePlan& plan);
std::string check_reset_seed_sensitivity(const EnvironmentFactory& factory, const EpisodePlan& plan);
std::string check_observations(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                               const EpisodePlan& plan);
std::string check_invalid_actions_refused(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                                          const EpisodePlan& plan);
std::string check_end_flags(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                            const EpisodePlan& plan);
std::string check_step_cap(const EnvironmentFactory& factory, const EpisodePlan& plan);
std::string check_step_after_end(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                                 const EpisodePlan& plan);
std::string check_thread_independence(const EnvironmentFactory& factory, const EpisodePlan& plan,
                                      const EnvironmentConformanceOptions& options);

}  // namespace ebnn::conformance
