#pragma once
// A unit's final Q, saved in its run folder (`ebnn run --save-q`) so that
// the policy can be evaluated again or watched (`ebnn evaluate`, `ebnn
// trajectory`) without training:
//
//   runs/<stem>-seed<seed>.q/manifest.json     what the Q is (written last: its presence means complete)
//   runs/<stem>-seed<seed>.q/action<a>.model   action a's approximator, a model file (model_file.hpp)
//
// The manifest names the unit (variant, seed), the Q plugin, the value
// scale and the bounds of the QFunction, the observation size, the action
// count and, per action, its model file or null for an action that was
// never fitted (its Q is 0). Loading checks every model file as
// load_model_file does, so a corrupt or truncated file is refused.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ebnn/experiment/plan.hpp"
#include "ebnn/rl/q_function.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

inline constexpr int kSavedQFormat = 1;

/// The folder of a unit's saved Q: `run_dir`/runs/<unit_id>.q.
std::filesystem::path saved_q_dir(const std::filesystem::path& run_dir, const std::string& unit_id);

/// Whether `dir` holds a complete saved Q (its manifest).
bool has_saved_q(const std::filesystem::path& dir);

/// Writes `q`, the final Q of the unit (variant, seed) of `plan`, into `dir`
/// (replacing what is there), the manifest last.
void save_q(const std::filesystem::path& dir, const ExperimentPlan& plan, const VariantPlan& variant,
            std::uint64_t seed, const rl::QFunction& q);

struct SavedQ {
    std::string variant;
    std::uint64_t seed = 0;
    std::string plugin;
    rl::QFunction q;  ///< fixed (it cannot be trained further), bounds as saved
};

/// Loads the saved Q in `dir`, refusing (ModelFileError naming the file)
/// a missing or malformed manifest, a model file that fails its checks, and
/// one whose sizes are not `observation_dim` x `action_count`.
SavedQ load_saved_q(const std::filesystem::path& dir, PluginRegistry& registry, long long observation_dim,
                    int action_count);

}  // namespace ebnn::experiment
