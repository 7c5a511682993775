#include "ebnn/rl/exploration_diagnostics.hpp"

#include "ebnn/rl/td_targets.hpp"

namespace ebnn::rl {

const char* to_string(EpisodeEnd end) {
    switch (end) {
        case EpisodeEnd::goal: return "goal";
        case EpisodeEnd::crash: return "crash";
        case EpisodeEnd::timeout: return "timeout";
    }
    return "?";
}

ExplorationDiagnostics diagnose_episode(const Episode& episode, bool success, const QFunction& q) {
    ExplorationDiagnostics d;
    d.end = success ? EpisodeEnd::goal : episode.terminated ? EpisodeEnd::crash : EpisodeEnd::timeout;
    const Index T = episode.length();
    if (T == 0) return d;
    const Matrix values = episode_q_values(episode, q);
    double spread = 0.0;
    Index tied = 0;
    for (Index t = 0; t < T; ++t) {
        const auto col = values.col(t);
        const double best = col.maxCoeff();
        spread += best - col.minCoeff();
        tied += (col.array() == best).count() > 1 ? 1 : 0;
    }
    d.q_spread = spread / static_cast<double>(T);
    d.tied_fraction = static_cast<double>(tied) / static_cast<double>(T);
    return d;
}

}  // namespace ebnn::rl
