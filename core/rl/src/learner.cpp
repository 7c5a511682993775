#include "ebnn/rl/learner.hpp"

#include <string>

#include "ebnn/error.hpp"
#include "ebnn/rl/true_slopes.hpp"

namespace ebnn::rl {

namespace {

void check_observation(const Vector& obs, Index dim) {
    if (obs.size() != dim)
        throw DimensionError("the environment returned an observation of size " + std::to_string(obs.size()) +
                             ", it declared " + std::to_string(dim));
}

}  // namespace

EpisodeOutcome greedy_rollout(Environment& env, const QFunction& q, std::uint64_t seed, int max_steps,
                              double success_reward) {
    EpisodeOutcome out;
    Matrix s = env.reset(seed);
    check_observation(s.col(0), q.observation_dim());
    Matrix values(q.action_count(), 1);
    for (int step = 0; step < max_steps; ++step) {
        q.values(s, values);
        const StepResult r = env.step(greedy_action(values, 0));
        ++out.steps;
        out.total_reward += r.reward;
        if (r.terminated) {
            out.success = r.reward > success_reward;
            break;
        }
        if (r.truncated) break;
        s.col(0) = r.observation;
    }
    return out;
}

Evaluation evaluate_greedy(Environment& env, const QFunction& q, const std::vector<std::uint64_t>& starts,
                           int max_steps, double success_reward) {
    Evaluation e;
    if (starts.empty()) return e;
    for (const auto seed : starts) {
        const auto outcome = greedy_rollout(env, q, seed, max_steps, success_reward);
        e.success_rate += outcome.success ? 1.0 : 0.0;
        e.mean_steps += outcome.steps;
    }
    e.success_rate /= static_cast<double>(starts.size());
    e.mean_steps /= static_cast<double>(starts.size());
    return e;
}

Learner::Learner(Environment& env, QFunction q, std::shared_ptr<const ActionModels> models,
                 const ArbitrationPolicy& arbitration, LearnerSettings settings, std::uint64_t exploration_seed)
    : env_(env),
      q_(std::move(q)),
      models_(std::move(models)),
      arbitration_(arbitration),
      settings_(settings),
      exploration_(settings.exploration, exploration_seed) {
    if (env_.observation_dim() != q_.observation_dim() || env_.action_count() != q_.action_count())
        throw DimensionError("Q does not fit the environment: " + std::to_string(q_.action_count()) +
                             " approximators with input " + std::to_string(q_.observation_dim()) + " for " +
                             std::to_string(env_.action_count()) + " actions and observations of size " +
                             std::to_string(env_.observation_dim()));
    if (models_ && (models_->observation_dim() != env_.observation_dim() ||
                    models_->action_count() != env_.action_count()))
        throw DimensionError("the domain theory has " + std::to_string(models_->action_count()) +
                             " action models over observations of size " +
                             std::to_string(models_->observation_dim()) + "; the environment has " +
                             std::to_string(env_.action_count()) + " actions and observations of size " +
                             std::to_string(env_.observation_dim()));
    if (settings_.max_steps < 1) throw ConfigError("max_steps must be at least 1");
    q_.set_bounds(settings_.q_min, settings_.q_max);
    use_slopes_ = models_ != nullptr && q_.supports_slopes();
    derivatives_ = transition_derivatives_of(env_);
    if (use_slopes_ && arbitration_.needs_true_slope_error()) {
        if (!derivatives_)
            throw ConfigError("arbitration " + arbitration_.describe() +
                              " needs an environment that offers its true transition derivatives; this one does not");
        record_truth_ = true;
    }
}

void Learner::observe_slopes(SlopeObserver observer, int every) {
    if (!derivatives_)
        throw ConfigError("slope diagnostics need an environment that offers its true transition derivatives; "
                          "this one does not");
    if (every < 1) throw ConfigError("slope diagnostics: every must be at least 1");
    slope_observer_ = std::move(observer);
    observe_every_ = every;
    record_truth_ = use_slopes_;
}

EpisodeOutcome Learner::explore(std::uint64_t seed) {
    exploration_.begin_episode(static_cast<int>(episodes_.size()));
    const Index n = env_.observation_dim();
    std::vector<Vector> states{env_.reset(seed)};
    check_observation(states[0], n);
    Episode ep;
    std::vector<double> rewards;
    EpisodeOutcome out;
    Matrix values(q_.action_count(), 1);
    for (int step = 0; step < settings_.max_steps; ++step) {
        q_.values(states.back(), values);
        const int a = exploration_.choose(values.col(0));
        if (record_truth_) ep.true_derivatives.push_back(derivatives_->transition_derivatives(a));
        StepResult r = env_.step(a);
        check_observation(r.observation, n);
        ep.actions.push_back(a);
        rewards.push_back(r.reward);
        states.push_back(std::move(r.observation));
        ++out.steps;
        out.total_reward += r.reward;
        if (r.terminated) {
            ep.terminated = true;
            out.success = r.reward > settings_.success_reward;
            break;
        }
        if (r.truncated) break;
    }
    ep.states.resize(n, static_cast<Index>(states.size()));
    for (std::size_t t = 0; t < states.size(); ++t) ep.states.col(static_cast<Index>(t)) = states[t];
    ep.rewards = Eigen::Map<const Vector>(rewards.data(), static_cast<Index>(rewards.size()));
    if (models_) record_step_errors(ep, *models_);
    episodes_.push_back(std::move(ep));
    return out;
}

ReplayStats Learner::replay() {
    const int A = q_.action_count();
    const Index n = env_.observation_dim();
    // Per action: how many examples, then fill them in episode order.
    std::vector<Index> count(static_cast<std::size_t>(A), 0);
    for (const auto& ep : episodes_)
        for (int a : ep.actions) ++count[static_cast<std::size_t>(a)];
    std::vector<TrainingSet> sets(static_cast<std::size_t>(A));
    for (int a = 0; a < A; ++a) {
        auto& set = sets[static_cast<std::size_t>(a)];
        const Index m = count[static_cast<std::size_t>(a)];
        set.inputs.resize(n, m);
        set.targets.resize(1, m);
        if (use_slopes_) set.allocate_slopes();
    }
    std::vector<Index> filled(static_cast<std::size_t>(A), 0);
    ReplayStats stats;
    double alpha_sum = 0.0;
    ++replays_;
    const bool oracle = record_truth_ && arbitration_.needs_true_slope_error();
    const bool observe = record_truth_ && slope_observer_ && replays_ % observe_every_ == 0;
    SlopeRecord record;
    record.replay = replays_;
    // Targets use the Q of the previous fit throughout (all computed before any refit).
    for (std::size_t e = 0; e < episodes_.size(); ++e) {
        const Episode& ep = episodes_[e];
        const Matrix values = episode_q_values(ep, q_);
        const Vector y = td_targets(ep, values, settings_.td);
        Matrix g, g_true;
        Vector delta;
        if (use_slopes_) {
            g = td_slopes(ep, values, q_, *models_, settings_.td);
            delta = explanation_errors(ep, settings_.replay.delta_mode, settings_.td);
        }
        if (oracle || observe) g_true = true_td_slopes(ep, values, q_, settings_.td);
        for (Index t = 0; t < ep.length(); ++t) {
            const auto a = static_cast<std::size_t>(ep.actions[static_cast<std::size_t>(t)]);
            auto& set = sets[a];
            const Index i = filled[a]++;
            set.inputs.col(i) = ep.states.col(t);
            set.targets(0, i) = y[t];
            if (use_slopes_) {
                set.slopes.col(i) = g.col(t);
                const double clip = settings_.replay.slope_clip;
                if (const double norm = g.col(t).norm(); clip > 0.0 && norm > clip) set.slopes.col(i) *= clip / norm;
                double error = 0.0;
                if (oracle || observe)
                    error = slope_error(ep.true_derivatives[static_cast<std::size_t>(t)], set.slopes.col(i),
                                        g_true.col(t));
                set.slope_weights[i] = oracle ? arbitration_.alpha_given_slope_error(delta[t], error)
                                              : arbitration_.alpha(delta[t]);
                alpha_sum += set.slope_weights[i];
                if (observe) {
                    record.episode = static_cast<Index>(e);
                    record.step = t;
                    record.action = static_cast<int>(a);
                    record.delta = delta[t];
                    record.alpha = set.slope_weights[i];
                    record.slope_error = error;
                    record.extracted = set.slopes.col(i);
                    record.truth = g_true.col(t);
                    slope_observer_(record);
                }
            }
            ++stats.examples;
        }
    }
    for (int a = 0; a < A; ++a)
        if (count[static_cast<std::size_t>(a)] > 0) q_.fit(a, std::move(sets[static_cast<std::size_t>(a)]));
    stats.mean_alpha = stats.examples > 0 ? alpha_sum / static_cast<double>(stats.examples) : 0.0;
    return stats;
}

}  // namespace ebnn::rl
