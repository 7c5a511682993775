#pragma once
// EBNN Q-learning with experience replay (paper Sec. 3 and 4.3): act with an
// exploration policy, keep every episode, and after each one re-estimate all
// targets (Eq. 4) and slopes (Eq. 7) by replaying the episodes backwards,
// weight each slope by alpha = arbitration(delta), and refit every Q_a.
#include <functional>
#include <memory>
#include <vector>

#include "ebnn/arbitration.hpp"
#include "ebnn/environment.hpp"
#include "ebnn/rl/action_models.hpp"
#include "ebnn/rl/exploration.hpp"
#include "ebnn/rl/q_function.hpp"
#include "ebnn/rl/td_targets.hpp"
#include "ebnn/transition_derivatives.hpp"

namespace ebnn::rl {

/// How the learner replays its memory after every episode: all episodes,
/// backwards, re-estimating every target and slope (paper Sec. 4.3).
struct ReplaySettings {
    DeltaMode delta_mode = DeltaMode::step;  ///< the delta that arbitration weighs a slope by
    double slope_clip = 0.0;  ///< > 0: target slopes longer than this are scaled down to it
};

struct LearnerSettings {
    TdSettings td;
    int max_steps = 100;  ///< learner's own step cap (truncation) on top of the environment's
    ExplorationSettings exploration;
    ReplaySettings replay;
    double success_reward = 0.0;  ///< a terminal step with reward > this is a success
    double q_min = -100.0, q_max = 100.0;  ///< QFunction::set_bounds (the pay-off range)
};

struct EpisodeOutcome {
    int steps = 0;
    double total_reward = 0.0;
    bool success = false;
};

struct ReplayStats {
    double mean_alpha = 0.0;  ///< over every example of the replay
    Index examples = 0;
};

/// One replayed example as the slope oracle sees it (rl/true_slopes.hpp).
struct SlopeRecord {
    int replay = 0;   ///< the replay after episode `replay` (1-based)
    Index episode = 0, step = 0;  ///< the example: step `step` of episode `episode` (0-based)
    int action = 0;
    double delta = 0.0, alpha = 0.0;
    double slope_error = 0.0;  ///< |P g - g*|
    Vector extracted;  ///< g: the target slope as fitted (after slope_clip)
    Vector truth;      ///< g*: the same chain through the true derivatives
};
using SlopeObserver = std::function<void(const SlopeRecord&)>;

struct Evaluation {
    double success_rate = 0.0;  ///< fraction of test starts that reach the goal
    double mean_steps = 0.0;    ///< mean episode length over all test starts
};

/// Greedy rollout from reset(seed), at most max_steps steps.
EpisodeOutcome greedy_rollout(Environment& env, const QFunction& q, std::uint64_t seed, int max_steps,
                              double success_reward);

/// Greedy policy from each start seed.
Evaluation evaluate_greedy(Environment& env, const QFunction& q, const std::vector<std::uint64_t>& starts,
                           int max_steps, double success_reward);

class Learner {
public:
    /// `models` may be null (pure induction: no slopes). The learner keeps
    /// references to env and arbitration; they must outlive it.
    Learner(Environment& env, QFunction q, std::shared_ptr<const ActionModels> models,
            const ArbitrationPolicy& arbitration, LearnerSettings settings, std::uint64_t exploration_seed);

    /// One exploring episode from reset(seed), recorded into memory.
    EpisodeOutcome explore(std::uint64_t seed);
    /// Re-estimate every target and slope from all episodes and refit each Q_a.
    ReplayStats replay();
    /// Show `observer` every example of every `every`-th replay, with its
    /// true slope. Throws ConfigError if the environment offers no true
    /// derivatives. Without a domain theory there are no slopes to show.
    void observe_slopes(SlopeObserver observer, int every);

    const QFunction& q() const { return q_; }
    const std::vector<Episode>& episodes() const { return episodes_; }

private:
    Environment& env_;
    QFunction q_;
    std::shared_ptr<const ActionModels> models_;
    const ArbitrationPolicy& arbitration_;
    LearnerSettings settings_;
    Exploration exploration_;
    std::vector<Episode> episodes_;
    bool use_slopes_;
    // The slope oracle: the environment's true derivatives (null if it has
    // none), recorded per step when the arbitration or an observer needs them.
    const DifferentiableEnvironment* derivatives_ = nullptr;
    bool record_truth_ = false;
    SlopeObserver slope_observer_;
    int observe_every_ = 1;
    int replays_ = 0;
};

}  // namespace ebnn::rl
