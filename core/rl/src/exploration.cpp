#include "ebnn/rl/exploration.hpp"

#include <cmath>

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn::rl {

std::string ExplorationSettings::describe() const {
    switch (policy) {
        case Policy::epsilon_greedy:
            return fmt::format("epsilon-greedy(epsilon={:g}, decay={:g}, min={:g})", epsilon, epsilon_decay,
                               epsilon_min);
        case Policy::boltzmann:
            return fmt::format("Boltzmann(T={:g}, decay={:g}, min={:g})", temperature, temperature_decay,
                               temperature_min);
        case Policy::greedy: return "greedy";
    }
    return "?";
}

Exploration::Exploration(ExplorationSettings settings, std::uint64_t seed)
    : settings_(settings), rng_(seed) {
    begin_episode(0);
}

void Exploration::begin_episode(int episode) {
    const double e = static_cast<double>(episode);
    epsilon_ = std::max(settings_.epsilon_min, settings_.epsilon * std::pow(settings_.epsilon_decay, e));
    temperature_ = std::max(settings_.temperature_min,
                            settings_.temperature * std::pow(settings_.temperature_decay, e));
}

int Exploration::greedy_random_tie(ConstVectorRef q) {
    const double best = q.maxCoeff();
    int ties = 0;
    for (Index a = 0; a < q.size(); ++a) ties += q[a] == best;
    auto pick = static_cast<int>(rng_.below(static_cast<std::uint64_t>(ties)));
    for (Index a = 0; a < q.size(); ++a)
        if (q[a] == best && pick-- == 0) return static_cast<int>(a);
    return 0;
}

int Exploration::choose(ConstVectorRef q) {
    // A NaN ties with nothing (greedy would have no action to pick) and turns
    // every Boltzmann weight into NaN: refuse it rather than pick at random.
    if (q.size() == 0) throw DimensionError("exploration: no actions to choose from");
    for (Index a = 0; a < q.size(); ++a)
        if (!std::isfinite(q[a]))
            throw NumericalError(fmt::format("exploration: the Q value of action {} is {}", a, q[a]));
    const auto n = static_cast<std::uint64_t>(q.size());
    switch (settings_.policy) {
        case ExplorationSettings::Policy::epsilon_greedy:
            if (rng_.uniform() < epsilon_) return static_cast<int>(rng_.below(n));
            return greedy_random_tie(q);
        case ExplorationSettings::Policy::boltzmann: {
            weights_ = ((q.array() - q.maxCoeff()) / temperature_).exp();
            double u = rng_.uniform() * weights_.sum();
            for (Index a = 0; a < q.size(); ++a) {
                u -= weights_[a];
                if (u < 0.0) return static_cast<int>(a);
            }
            return static_cast<int>(q.size() - 1);
        }
        case ExplorationSettings::Policy::greedy: return greedy_random_tie(q);
    }
    return 0;
}

}  // namespace ebnn::rl
