#include "ebnn/environment_conformance.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "conformance_support.hpp"
#include "ebnn/environment.hpp"
#include "ebnn/error.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"

namespace ebnn {

const std::vector<std::string>& environment_check_names() {
    static const std::vector<std::string> names = conformance::after_plugin_checks({
        "construction",
        "reset determinism",
        "reset seed sensitivity",
        "observations",
        "invalid actions refused",
        "terminated/truncated semantics",
        "step cap",
        "step after the end",
        "thread independence",
    });
    return names;
}

namespace {

using namespace conformance;

struct Step {
    Vector observation;
    double reward = 0.0;
    bool terminated = false, truncated = false;
};

/// One episode: the start, then steps with actions from a seeded stream,
/// until it ends or `max_steps` steps were taken.
struct Trajectory {
    Vector start;
    std::string start_info;
    std::vector<int> actions;
    std::vector<Step> steps;
    bool ended() const { return !steps.empty() && (steps.back().terminated || steps.back().truncated); }
};

/// Which episode: the reset seed and the seed of its actions.
struct Episode {
    std::uint64_t seed, action_seed;
};

Trajectory rollout(Environment& env, const Episode& episode, int max_steps) {
    Trajectory t;
    t.start = env.reset(episode.seed);
    t.start_info = env.reset_info().dump();
    Rng actions(episode.action_seed);
    const auto n = static_cast<std::uint64_t>(env.action_count());
    for (int k = 0; k < max_steps && !t.ended(); ++k) {
        const int a = static_cast<int>(actions.below(n));
        StepResult r = env.step(a);
        t.actions.push_back(a);
        t.steps.push_back({std::move(r.observation), r.reward, r.terminated, r.truncated});
    }
    return t;
}

/// "" if a and b are the same episode bit for bit, else where they differ.
std::string difference(const Trajectory& a, const Trajectory& b) {
    if (!identical(a.start, b.start)) return "the start observations differ";
    if (a.start_info != b.start_info) return "reset_info() differs: " + a.start_info + " vs " + b.start_info;
    const std::size_t n = std::min(a.steps.size(), b.steps.size());
    for (std::size_t k = 0; k < n; ++k) {
        const Step &x = a.steps[k], &y = b.steps[k];
        if (!identical(x.observation, y.observation) || !identical(Vector::Constant(1, x.reward), Vector::Constant(1, y.reward)) ||
            x.terminated != y.terminated || x.truncated != y.truncated)
            return fmt::format("step {} differs", k + 1);
    }
    if (a.steps.size() != b.steps.size())
        return fmt::format("one episode took {} steps, the other {}", a.steps.size(), b.steps.size());
    return "";
}

std::string describe(const Episode& e) { return fmt::format("reset seed {}", e.seed); }

}  // namespace

ConformanceReport check_environment_plugin(PluginRegistry& registry, const std::string& name_or_path,
                                           const EnvironmentConformanceOptions& options) {
    ConformanceReport report;
    const std::string ref = open_plugin(registry, name_or_path, PluginKind::environment, report);
    const nlohmann::json resolved = check_metadata_and_schema(registry, ref, options.params, report);
    check_unknown_key_refused(report,
                              [&](const nlohmann::json& params) { registry.create_environment(ref, params, "check-plugin"); });

    auto make = [&](const nlohmann::json& params) { return registry.create_environment(ref, params, "check-plugin"); };
    std::vector<Episode> episodes;
    for (int i = 0; i < std::max(2, options.episodes); ++i)
        episodes.push_back({derive_seed(options.seed, fmt::format("conformance/env/{}", i)),
                            derive_seed(options.seed, fmt::format("conformance/actions/{}", i))});
    const int max_steps = std::max(1, options.max_rollout_steps);

    std::shared_ptr<Environment> env;
    Index dim = 0;
    int actions = 0;
    auto need_env = [&] { require(env != nullptr, "skipped: no environment (see construction)"); };
    run_check(report, "construction", [&] {
        require(!resolved.is_null(), "skipped: parameters did not resolve");
        auto made = make(resolved);
        dim = made->observation_dim();
        actions = made->action_count();
        require(dim > 0, fmt::format("observation_dim() is {}", dim));
        require(actions > 0, fmt::format("action_count() is {}", actions));
        env = std::move(made);
        return fmt::format("{} observations, {} actions", dim, actions);
    });

    run_check(report, "reset determinism", [&] {
        need_env();
        // Two objects, and the same object again after an episode, from the
        // same seed with the same actions: the same episode bit for bit.
        auto other = make(resolved);
        for (const Episode& e : episodes) {
            const Trajectory a = rollout(*env, e, max_steps), b = rollout(*other, e, max_steps);
            const Trajectory again = rollout(*env, e, max_steps);
            const std::string d = difference(a, b), d_again = difference(a, again);
            require(d.empty(), describe(e) + ", same actions, two objects: " + d);
            require(d_again.empty(), describe(e) + ", same actions, the same object again: " + d_again);
        }
        return fmt::format("{} seeds, each twice on two objects: identical episodes", episodes.size());
    });

    run_check(report, "reset seed sensitivity", [&] {
        need_env();
        std::vector<std::pair<Vector, std::string>> starts;
        for (const Episode& e : episodes) {
            const Vector start = env->reset(e.seed);
            const std::string info = env->reset_info().dump();
            const bool seen = std::any_of(starts.begin(), starts.end(),
                                          [&](const auto& s) { return identical(s.first, start) && s.second == info; });
            if (!seen) starts.emplace_back(start, info);
        }
        require(starts.size() > 1, fmt::format("{} seeds all give the same start: reset(seed) ignores its seed",
                                               episodes.size()));
        return fmt::format("{} distinct starts from {} seeds", starts.size(), episodes.size());
    });

    run_check(report, "observations", [&] {
        need_env();
        long steps = 0;
        for (const Episode& e : episodes) {
            const Trajectory t = rollout(*env, e, max_steps);
            require(t.start.size() == dim, fmt::format("{}: reset() returned {} values, observation_dim() is {}",
                                                       describe(e), t.start.size(), dim));
            require(t.start.allFinite(), describe(e) + ": reset() returned NaN or infinity");
            for (std::size_t k = 0; k < t.steps.size(); ++k) {
                const Step& s = t.steps[k];
                const std::string where = fmt::format("{}, step {}", describe(e), k + 1);
                require(s.observation.size() == dim, fmt::format("{}: {} values, observation_dim() is {}", where,
                                                                 s.observation.size(), dim));
                require(s.observation.allFinite(), where + ": observation holds NaN or infinity");
                require(std::isfinite(s.reward), where + fmt::format(": reward {}", s.reward));
            }
            steps += static_cast<long>(t.steps.size());
        }
        return fmt::format("{} episodes, {} steps: {} finite values each, finite rewards", episodes.size(), steps,
                           dim);
    });

    run_check(report, "invalid actions refused", [&] {
        need_env();
        for (const int a : {-1, actions, actions + 1000}) {
            env->reset(episodes[0].seed);
            expect_throw<Error>([&] { env->step(a); }, fmt::format("step({}) with {} actions", a, actions),
                                "an ebnn::Error");
        }
        return fmt::format("step(-1), step({}), step({}) -> ebnn::Error", actions, actions + 1000);
    });

    run_check(report, "terminated/truncated semantics", [&] {
        need_env();
        int terminated = 0, truncated = 0;
        for (const Episode& e : episodes) {
            const Trajectory t = rollout(*env, e, max_steps);
            for (std::size_t k = 0; k < t.steps.size(); ++k)
                require(!(t.steps[k].terminated && t.steps[k].truncated),
                        fmt::format("{}, step {}: terminated and truncated both set (a terminal state is "
                                    "not cut; truncated means: bootstrap)",
                                    describe(e), k + 1));
            if (t.ended()) (t.steps.back().terminated ? terminated : truncated) += 1;
            // An ended episode is followed by a normal one after reset().
            if (t.ended()) {
                const Vector start = env->reset(e.seed);
                require(start.size() == dim, describe(e) + ": reset() after the end gave a wrong-sized observation");
                env->step(0);
            }
        }
        return fmt::format("{} terminated, {} truncated, {} cut by the checker; never both; reset after the end works",
                           terminated, truncated, static_cast<int>(episodes.size()) - terminated - truncated);
    });

    // With the cap parameter set small, every episode ends by then.
    const bool has_cap = [&] {
        if (resolved.is_null() || !resolved.contains("max_steps")) return false;
        return resolved["max_steps"].is_number_integer();
    }();
    const int cap = std::max(1, options.step_cap);
    auto capped = [&] {
        nlohmann::json params = resolved;
        params["max_steps"] = cap;
        return make(params);
    };
    run_check(report, "step cap", [&] {
        need_env();
        if (!has_cap) {
            for (const Episode& e : episodes) {
                const Trajectory t = rollout(*env, e, max_steps);
                require(!t.ended() || !t.steps.back().truncated,
                        describe(e) + ": truncated, but the plugin has no \"max_steps\" parameter");
            }
            return std::string("no \"max_steps\" parameter: the host's cap applies; never truncated");
        }
        auto small = capped();
        int truncated = 0;
        for (const Episode& e : episodes) {
            const Trajectory t = rollout(*small, e, 10 * cap);
            require(t.ended() && static_cast<int>(t.steps.size()) <= cap,
                    fmt::format("{}: max_steps {} but the episode ran {} steps{}", describe(e), cap, t.steps.size(),
                                t.ended() ? "" : " without ending"));
            for (std::size_t k = 0; k + 1 < t.steps.size(); ++k)
                require(!t.steps[k].truncated, fmt::format("{}: truncated at step {}, before the cap {}", describe(e),
                                                           k + 1, cap));
            if (static_cast<int>(t.steps.size()) == cap && !t.steps.back().terminated) {
                require(t.steps.back().truncated,
                        fmt::format("{}: the step reaching the cap {} is not truncated", describe(e), cap));
                ++truncated;
            }
        }
        require(truncated > 0, fmt::format("max_steps {}: no episode reached the cap", cap));
        return fmt::format("max_steps {}: {} of {} episodes truncated at exactly step {}, the rest terminated before",
                           cap, truncated, episodes.size(), cap);
    });

    run_check(report, "step after the end", [&] {
        need_env();
        // After terminated or truncated, step() is either refused with an
        // ebnn::Error (the host reports it) or defined (a well-formed result);
        // anything else would crash or mislead the host.
        // Episodes of the capped environment end truncated, most of the
        // default one's terminated: both cases are tried where they occur.
        std::vector<std::string> seen;
        for (const auto& ended_env : {has_cap ? capped() : make(resolved), make(resolved)})
            for (const Episode& e : episodes) {
                const Trajectory t = rollout(*ended_env, e, max_steps);
                if (!t.ended()) continue;
                const std::string how = t.steps.back().terminated ? "terminated" : "truncated";
                if (std::find(seen.begin(), seen.end(), how) != seen.end()) continue;
                try {
                    const StepResult r = ended_env->step(0);
                    require(r.observation.size() == dim && r.observation.allFinite() && std::isfinite(r.reward),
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
        require(!seen.empty(), fmt::format("no episode ended within {} steps", max_steps));
        std::string cases;
        for (const auto& s : seen) cases += (cases.empty() ? "" : ", ") + s;
        return "after " + cases + ": refused with an ebnn::Error or well-formed";
    });

    run_check(report, "thread independence", [&] {
        need_env();
        // Several environments stepping at once in threads give the episodes
        // they give one after another: nothing shared between objects. The
        // threads run different episodes at the same time, for a minimum time.
        std::vector<Trajectory> reference;
        for (const Episode& e : episodes) reference.push_back(rollout(*make(resolved), e, max_steps));
        const int threads = std::max(2, options.threads);
        std::vector<std::shared_ptr<Environment>> envs;
        for (int t = 0; t < threads; ++t) envs.push_back(make(resolved));
        std::atomic<long> runs{0};
        const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(options.race_seconds);
        ThreadRace race;
        const std::string failure = race.run(threads, [&](int t) {
            for (std::size_t round = 0; !race.stopped(); ++round) {
                const std::size_t i = (round + static_cast<std::size_t>(t)) % episodes.size();
                const std::string d =
                    difference(rollout(*envs[static_cast<std::size_t>(t)], episodes[i], max_steps), reference[i]);
                ++runs;
                if (!d.empty()) race.fail(fmt::format("{} on thread {}: {}", describe(episodes[i]), t, d));
                if (round >= 2 * episodes.size() && std::chrono::steady_clock::now() >= until) break;
            }
        });
        require(failure.empty(), "an episode run in a thread differs from the same episode run alone: " + failure);
        return fmt::format("{} threads, {} episodes: identical to sequential", threads, runs.load());
    });

    return report;
}

}  // namespace ebnn
