#include "environment_checks.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "ebnn/error.hpp"

namespace ebnn::conformance {

std::string check_env_construction(const EnvironmentFactory& factory) {
    const EnvironmentShape shape = build_shape(factory);
    return fmt::format("{} observations, {} actions", shape.observation_dim, shape.actions);
}

std::string check_reset_determinism(const EnvironmentFactory& factory, const EpisodePlan& plan) {
    // Two objects, and the same object again after an episode, from the
    // same seed with the same actions: the same episode bit for bit.
    auto env = factory.make(), other = factory.make();
    for (const Episode& e : plan.episodes) {
        const Trajectory a = rollout(*env, e, plan.max_steps), b = rollout(*other, e, plan.max_steps);
        const Trajectory again = rollout(*env, e, plan.max_steps);
        const std::string d = difference(a, b), d_again = difference(a, again);
        require(d.empty(), describe(e) + ", same actions, two objects: " + d);
        require(d_again.empty(), describe(e) + ", same actions, the same object again: " + d_again);
    }
    return fmt::format("{} seeds, each twice on two objects: identical episodes", plan.episodes.size());
}

std::string check_reset_seed_sensitivity(const EnvironmentFactory& factory, const EpisodePlan& plan) {
    auto env = factory.make();
    std::vector<std::pair<Vector, std::string>> starts;
    for (const Episode& e : plan.episodes) {
        const Vector start = env->reset(e.seed);
        const std::string info = env->reset_info().dump();
        const bool seen = std::any_of(starts.begin(), starts.end(),
                                      [&](const auto& s) { return identical(s.first, start) && s.second == info; });
        if (!seen) starts.emplace_back(start, info);
    }
    require(starts.size() > 1,
            fmt::format("{} seeds all give the same start: reset(seed) ignores its seed", plan.episodes.size()));
    return fmt::format("{} distinct starts from {} seeds", starts.size(), plan.episodes.size());
}

std::string check_observations(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                               const EpisodePlan& plan) {
    const Index dim = shape.observation_dim;
    auto env = factory.make();
    long steps = 0;
    for (const Episode& e : plan.episodes) {
        const Trajectory t = rollout(*env, e, plan.max_steps);
        require(t.start.size() == dim, fmt::format("{}: reset() returned {} values, observation_dim() is {}",
                                                   describe(e), t.start.size(), dim));
        require(t.start.allFinite(), describe(e) + ": reset() returned NaN or infinity");
        for (std::size_t k = 0; k < t.steps.size(); ++k) {
            const Step& s = t.steps[k];
            const std::string where = fmt::format("{}, step {}", describe(e), k + 1);
            require(s.observation.size() == dim,
                    fmt::format("{}: {} values, observation_dim() is {}", where, s.observation.size(), dim));
            require(s.observation.allFinite(), where + ": observation holds NaN or infinity");
            require(std::isfinite(s.reward), where + fmt::format(": reward {}", s.reward));
        }
        steps += static_cast<long>(t.steps.size());
    }
    return fmt::format("{} episodes, {} steps: {} finite values each, finite rewards", plan.episodes.size(), steps,
                       dim);
}

std::string check_invalid_actions_refused(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                                          const EpisodePlan& plan) {
    const int actions = shape.actions;
    auto env = factory.make();
    for (const int a : {-1, actions, actions + 1000}) {
        env->reset(plan.episodes[0].seed);
        expect_throw<Error>([&] { env->step(a); }, fmt::format("step({}) with {} actions", a, actions),
                            "an ebnn::Error");
    }
    return fmt::format("step(-1), step({}), step({}) -> ebnn::Error", actions, actions + 1000);
}

std::string check_end_flags(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                            const EpisodePlan& plan) {
    auto env = factory.make();
    int terminated = 0, truncated = 0;
    for (const Episode& e : plan.episodes) {
        const Trajectory t = rollout(*env, e, plan.max_steps);
        for (std::size_t k = 0; k < t.steps.size(); ++k)
            require(!(t.steps[k].terminated && t.steps[k].truncated),
                    fmt::format("{}, step {}: terminated and truncated both set (a terminal state is "
                                "not cut; truncated means: bootstrap)",
                                describe(e), k + 1));
        if (t.ended()) (t.steps.back().terminated ? terminated : truncated) += 1;
        // An ended episode is followed by a normal one after reset().
        if (t.ended()) {
            const Vector start = env->reset(e.seed);
            require(start.size() == shape.observation_dim,
                    describe(e) + ": reset() after the end gave a wrong-sized observation");
            env->step(0);
        }
    }
    return fmt::format("{} terminated, {} truncated, {} cut by the checker; never both; reset after the end works",
                       terminated, truncated, static_cast<int>(plan.episodes.size()) - terminated - truncated);
}

std::string check_step_cap(const EnvironmentFactory& factory, const EpisodePlan& plan) {
    // With the cap parameter set small, every episode ends by then.
    if (!factory.has_cap()) {
        auto env = factory.make();
        for (const Episode& e : plan.episodes) {
            const Trajectory t = rollout(*env, e, plan.max_steps);
            require(!t.ended() || !t.steps.back().truncated,
                    describe(e) + ": truncated, but the plugin has no \"max_steps\" parameter");
        }
        return "no \"max_steps\" parameter: the host's cap applies; never truncated";
    }
    const int cap = factory.cap();
    auto small = factory.make_capped();
    int truncated = 0;
    for (const Episode& e : plan.episodes) {
        const Trajectory t = rollout(*small, e, 10 * cap);
        require(t.ended() && static_cast<int>(t.steps.size()) <= cap,
                fmt::format("{}: max_steps {} but the episode ran {} steps{}", describe(e), cap, t.steps.size(),
                            t.ended() ? "" : " without ending"));
        for (std::size_t k = 0; k + 1 < t.steps.size(); ++k)
            require(!t.steps[k].truncated,
                    fmt::format("{}: truncated at step {}, before the cap {}", describe(e), k + 1, cap));
        if (static_cast<int>(t.steps.size()) == cap && !t.steps.back().terminated) {
            require(t.steps.back().truncated,
                    fmt::format("{}: the step reaching the cap {} is not truncated", describe(e), cap));
            ++truncated;
        }
    }
    require(truncated > 0, fmt::format("max_steps {}: no episode reached the cap", cap));
    return fmt::format("max_steps {}: {} of {} episodes truncated at exactly step {}, the rest terminated before", cap,
                       truncated, plan.episodes.size(), cap);
}

std::string check_step_after_end(const EnvironmentFactory& factory, const EnvironmentShape& shape,
                                 const EpisodePlan& plan) {
    // After terminated or truncated, step() is either refused with an
    // ebnn::Error (the host reports it) or defined (a well-formed result);
    // anything else would crash or mislead the host.
    // Episodes of the capped environment end truncated, most of the
    // default one's terminated: both cases are tried where they occur.
    std::vector<std::string> seen;
    for (const auto& ended_env : {factory.has_cap() ? factory.make_capped() : factory.make(), factory.make()})
        for (const Episode& e : plan.episodes) {
            const Trajectory t = rollout(*ended_env, e, plan.max_steps);
            if (!t.ended()) continue;
            const std::string how = t.steps.back().terminated ? "terminated" : "truncated";
            if (std::find(seen.begin(), seen.end(), how) != seen.end()) continue;
            try {
                const StepResult r = ended_env->step(0);
                require(r.observation.size() == shape.observation_dim && r.observation.allFinite() &&
                            std::isfinite(r.reward),
                        "step() after a " + how + " episode returned a malformed result (" +
                            std::to_string(r.observation.size()) + " values or non-finite ones)");
            } catch (const Error&) {
                // refused
            } catch (const CheckFailed&) {
                throw;
            } catch (const std::exception& ex) {
                throw CheckFailed("step() after a " + how + " episode threw " + exception_kind(ex) + " (" +
                                  short_error(ex) + "): refuse it with an ebnn::Error, or define it");
            }
            seen.push_back(how);
        }
    require(!seen.empty(), fmt::format("no episode ended within {} steps", plan.max_steps));
    std::string cases;
    for (const auto& s : seen) cases += (cases.empty() ? "" : ", ") + s;
    return "after " + cases + ": refused with an ebnn::Error or well-formed";
}

std::string check_thread_independence(const EnvironmentFactory& factory, const EpisodePlan& plan,
                                      const EnvironmentConformanceOptions& options) {
    // Several environments stepping at once in threads give the episodes
    // they give one after another: nothing shared between objects. The
    // threads run different episodes at the same time, for a minimum time.
    const auto& episodes = plan.episodes;
    std::vector<Trajectory> reference;
    for (const Episode& e : episodes) reference.push_back(rollout(*factory.make(), e, plan.max_steps));
    const int threads = std::max(2, options.threads);
    std::vector<std::shared_ptr<Environment>> envs;
    for (int t = 0; t < threads; ++t) envs.push_back(factory.make());
    std::atomic<long> runs{0};
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.race_seconds);
    ThreadRace race;
    const std::string failure = race.run(threads, [&](int t) {
        for (std::size_t round = 0; !race.stopped(); ++round) {
            const std::size_t i = (round + static_cast<std::size_t>(t)) % episodes.size();
            const std::string d =
                difference(rollout(*envs[static_cast<std::size_t>(t)], episodes[i], plan.max_steps), reference[i]);
            ++runs;
            if (!d.empty()) race.fail(fmt::format("{} on thread {}: {}", describe(episodes[i]), t, d));
            if (round >= 2 * episodes.size() && std::chrono::steady_clock::now() >= until) break;
        }
    });
    require(failure.empty(), "an episode run in a thread differs from the same episode run alone: " + failure);
    return fmt::format("{} threads, {} episodes: identical to sequential", threads, runs.load());
}

}  // namespace ebnn::conformance
