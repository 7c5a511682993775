#include "ebnn/rl/domain_theory_training.hpp"

#include <cmath>
#include <string>

#include "ebnn/error.hpp"
#include "ebnn/random.hpp"

namespace ebnn::rl {

TransitionSet sample_transitions(Environment& env, int per_action, int walk_length, double payoff_scale,
                                 std::uint64_t seed) {
    const int A = env.action_count();
    const Index n = env.observation_dim();
    if (per_action < 1 || walk_length < 1) throw ConfigError("sample_transitions: counts must be positive");
    TransitionSet data;
    data.inputs.assign(static_cast<std::size_t>(A), Matrix(n, per_action));
    data.targets.assign(static_cast<std::size_t>(A), Matrix(n + 1, per_action));
    std::vector<Index> filled(static_cast<std::size_t>(A), 0);
    int missing = A;
    Rng rng(seed);
    // Bound the work: a walk that records nothing new for this long means some
    // action can never be sampled.
    const long long max_steps = 1000LL * per_action * A + 10000;
    long long steps = 0;
    while (missing > 0) {
        Vector s = env.reset(rng.next());
        if (s.size() != n) throw DimensionError("environment observation size differs from its declaration");
        for (int k = 0; k < walk_length && missing > 0; ++k) {
            const int a = static_cast<int>(rng.below(static_cast<std::uint64_t>(A)));
            StepResult r = env.step(a);
            if (++steps > max_steps)
                throw Error("sample_transitions: gave up after " + std::to_string(max_steps) +
                            " steps; some action is never completed");
            auto& i = filled[static_cast<std::size_t>(a)];
            if (i < per_action) {
                data.inputs[static_cast<std::size_t>(a)].col(i) = s;
                auto target = data.targets[static_cast<std::size_t>(a)].col(i);
                target.head(n) = r.observation;
                target[n] = r.reward / payoff_scale;
                if (++i == per_action) --missing;
            }
            if (r.terminated || r.truncated) break;
            s = std::move(r.observation);
        }
    }
    return data;
}

ModelError action_model_error(const ActionModels& models, const TransitionSet& data) {
    ModelError e;
    double total = 0.0;
    Index count = 0;
    for (int a = 0; a < models.action_count(); ++a) {
        const auto& X = data.inputs[static_cast<std::size_t>(a)];
        const auto& Y = data.targets[static_cast<std::size_t>(a)];
        Matrix P(Y.rows(), Y.cols());
        models.model(a).predict_batch(X, P);
        const double sq = (P - Y).squaredNorm();
        e.rms_per_action.push_back(std::sqrt(sq / static_cast<double>(Y.size())));
        total += sq;
        count += Y.size();
    }
    e.rms = count > 0 ? std::sqrt(total / static_cast<double>(count)) : 0.0;
    return e;
}

std::vector<std::shared_ptr<Approximator>> train_action_models(const TransitionSet& data,
                                                               const ActionModelFactory& make) {
    std::vector<std::shared_ptr<Approximator>> models;
    for (std::size_t a = 0; a < data.inputs.size(); ++a) {
        auto model = make(static_cast<int>(a));
        TrainingSet set;
        set.inputs = data.inputs[a];
        set.targets = data.targets[a];
        model->fit(set);
        models.push_back(std::move(model));
    }
    return models;
}

}  // namespace ebnn::rl
