#pragma once
// What one exploring episode says about exploration: how it ended, and how
// the Q values the learner acted on were spread over the states it visited.
// An all-zero Q (no pay-off seen yet, and no slopes) ties every action, and
// exploration breaks exact ties at random: such an episode is a random walk.
#include "ebnn/rl/episode.hpp"
#include "ebnn/rl/q_function.hpp"

namespace ebnn::rl {

enum class EpisodeEnd { goal, crash, timeout };

/// "goal", "crash" or "timeout".
const char* to_string(EpisodeEnd end);

struct ExplorationDiagnostics {
    EpisodeEnd end = EpisodeEnd::timeout;
    /// Mean over the visited states s_0..s_{T-1} of max_a Q(s, a) - min_a Q(s, a), in pay-off units.
    double q_spread = 0.0;
    /// Fraction of the visited states s_0..s_{T-1} where two or more actions
    /// share the largest Q exactly (a greedy choice there is a coin toss).
    double tied_fraction = 0.0;
};

/// `episode` as recorded by Learner::explore, `success` its outcome, and `q`
/// the Q it acted on (the learner's Q before the replay that follows it). A
/// terminal step that is no success is a crash; an episode cut by a step cap
/// is a time-out.
ExplorationDiagnostics diagnose_episode(const Episode& episode, bool success, const QFunction& q);

}  // namespace ebnn::rl
