#pragma once
// A finished run folder opened for its saved policies (`ebnn run --save-q`):
// the plan it ran (from config.resolved.json), its units, the worlds a
// policy can be tested in and the greedy evaluation of a saved Q there,
// from the run's own test starts, so that the run's numbers come out again
// exactly. Used by `ebnn evaluate` and `ebnn trajectory`.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/experiment/run_folder.hpp"
#include "ebnn/experiment/saved_q.hpp"
#include "ebnn/rl/learner.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

struct SavedRun {
    SavedRun() = default;
    SavedRun(SavedRun&&) = default;  // moving keeps the variants where `units` point
    SavedRun(const SavedRun&) = delete;
    std::filesystem::path dir;
    ExperimentPlan plan;
    std::vector<Unit> units;  ///< every unit of the run, in run order (pointers into `plan`)
};

/// Opens run folder `dir`: its config.resolved.json, parsed and checked as
/// `ebnn run` would. Throws Error naming the folder if it is not a run folder.
SavedRun open_saved_run(const std::filesystem::path& dir, PluginRegistry& registry);

/// The units of `variant` (empty: every variant) with `seed` (none: every
/// seed). Throws Error listing the variants or seeds the run has when
/// either names none of them.
std::vector<const Unit*> select_units(const SavedRun& run, const std::string& variant,
                                      std::optional<std::uint64_t> seed);

/// A unit's saved Q; throws ModelFileError naming the folder (and --save-q)
/// when there is none, or as load_saved_q does.
SavedQ load_unit_q(const SavedRun& run, const Unit& unit, PluginRegistry& registry);

/// A world to test a policy in: "training" (the run's environment) or a test condition.
struct TestWorld {
    std::string name;
    PluginChoice environment;
};

/// "training", then the variant's evaluation.conditions (config order).
std::vector<TestWorld> worlds_of(const ExperimentPlan& plan, const VariantPlan& variant);

/// The test conditions of a file (schemas/conditions.schema.json:
/// {"conditions": [{"name", "params"}]}) for the run's environment plugin:
/// validated by the schema and by the plugin, of the training world's sizes.
/// Throws ConfigError or DimensionError naming the file and the JSON path.
std::vector<TestWorld> read_conditions_file(const std::filesystem::path& file, const ExperimentPlan& plan,
                                            PluginRegistry& registry);

/// The world named `name` among `worlds`; throws Error listing them if none is.
const TestWorld& find_world(const std::vector<TestWorld>& worlds, const std::string& name);

/// The unit's recorded result in `world` from its files (the last
/// episode's test for "training", conditions for the others); none when
/// the run did not test there.
std::optional<rl::Evaluation> recorded_result(const SavedRun& run, const Unit& unit, const std::string& world);

/// The saved Q's greedy policy from the unit's first `starts` test starts
/// (0: as many as the run used) in `world`, with the run's step cap and
/// success rule.
rl::Evaluation evaluate_saved_q(const rl::QFunction& q, const VariantPlan& variant, std::uint64_t seed,
                                const TestWorld& world, int starts, PluginRegistry& registry);

}  // namespace ebnn::experiment
