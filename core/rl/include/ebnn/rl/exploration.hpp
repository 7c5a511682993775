#pragma once
// How the learner picks actions while training. Parameters decay per episode:
// epsilon_e = max(epsilon_min, epsilon * epsilon_decay^e), and the same for the
// Boltzmann temperature.
#include <string>

#include "ebnn/random.hpp"
#include "ebnn/types.hpp"

namespace ebnn::rl {

struct ExplorationSettings {
    enum class Policy { epsilon_greedy, boltzmann, greedy } policy = Policy::epsilon_greedy;
    double epsilon = 0.2;
    double epsilon_decay = 0.97;
    double epsilon_min = 0.02;
    double temperature = 10.0;  ///< in reward units
    double temperature_decay = 0.95;
    double temperature_min = 0.5;

    std::string describe() const;
};

class Exploration {
public:
    Exploration(ExplorationSettings settings, std::uint64_t seed);
    /// Set the episode index the decays refer to.
    void begin_episode(int episode);
    /// Pick an action given Q(s, .) = q (size action_count). Greedy choices
    /// break exact ties at random (Q starts out 0 everywhere). A NaN or
    /// infinite value is a NumericalError naming the action.
    int choose(ConstVectorRef q);

private:
    int greedy_random_tie(ConstVectorRef q);
    ExplorationSettings settings_;
    Rng rng_;
    double epsilon_ = 0.0;
    double temperature_ = 1.0;
    Vector weights_;
};

}  // namespace ebnn::rl
