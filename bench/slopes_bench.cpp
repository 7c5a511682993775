// ebnn-slopes-bench: time EBNN's slope computation in Q-learning (Thrun 1995,
// Sec. 3, Eq. 7) on realistic episodes, through the public rl interfaces the
// learner calls in each replay:
//
//   td_slopes    rl::td_slopes over every recorded episode: per step one
//                gradient of Q at s_{t+1} and one VJP through the action
//                model's sensation part (Q values precomputed, as in replay)
//   step_errors  rl::record_step_errors: every transition's explanation error
//
// Cells are world x Q approximator: the environments `simworld` (4 sensations)
// and `xavier` (46), episodes of a uniformly random policy; action models are
// the paper's mlp obs-15-(obs+1) nets fitted on those transitions, Q is the
// paper's nearest-neighbour memory (k = 3) or an mlp obs-8-1 net, each fitted
// once on the episodes' Eq. 4 targets so that its gradient is not trivially 0.
// Everything is loaded by name through the plugin registry. Prints median ns
// per episode step; --csv writes the rows (bench/compare_slopes.py runs two
// builds of this program interleaved and prints their ratios).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "ebnn/error.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/td_targets.hpp"
#include "guarded_main.hpp"
#include "measure.hpp"

namespace ebnn::bench {
namespace {

constexpr std::uint64_t kSeed = 20260915;
constexpr double kPayoffScale = 100.0;  // the experiment schema's default
const rl::TdSettings kTd{0.9, 0.7};     // the paper's gamma and lambda

std::vector<rl::Episode> random_episodes(Environment& env, int count) {
    Rng policy(derive_seed(kSeed, "policy"));
    const auto actions = static_cast<std::uint64_t>(env.action_count());
    std::vector<rl::Episode> episodes;
    for (int e = 0; e < count; ++e) {
        std::vector<Vector> states{env.reset(derive_seed(kSeed, fmt::format("episode/{}", e)))};
        rl::Episode ep;
        std::vector<double> rewards;
        for (;;) {
            const int a = static_cast<int>(policy.below(actions));
            StepResult r = env.step(a);
            ep.actions.push_back(a);
            rewards.push_back(r.reward);
            states.push_back(std::move(r.observation));
            if (r.terminated) ep.terminated = true;
            if (r.terminated || r.truncated) break;
        }
        ep.states.resize(env.observation_dim(), static_cast<Index>(states.size()));
        for (std::size_t t = 0; t < states.size(); ++t) ep.states.col(static_cast<Index>(t)) = states[t];
        ep.rewards = Eigen::Map<const Vector>(rewards.data(), static_cast<Index>(rewards.size()));
        episodes.push_back(std::move(ep));
    }
    return episodes;
}

/// Per action, the transitions of `episodes` as inputs s_t and targets
/// [s_{t+1}; r_t / payoff_scale].
std::vector<TrainingSet> transitions(const std::vector<rl::Episode>& episodes, int actions) {
    std::vector<std::vector<std::pair<const rl::Episode*, Index>>> steps(static_cast<std::size_t>(actions));
    for (const auto& ep : episodes)
        for (Index t = 0; t < ep.length(); ++t) steps[static_cast<std::size_t>(ep.actions[static_cast<std::size_t>(t)])].push_back({&ep, t});
    std::vector<TrainingSet> sets(static_cast<std::size_t>(actions));
    for (std::size_t a = 0; a < sets.size(); ++a) {
        const Index n = episodes.front().observation_dim(), m = static_cast<Index>(steps[a].size());
        sets[a].inputs.resize(n, m);
        sets[a].targets.resize(n + 1, m);
        for (Index i = 0; i < m; ++i) {
            const auto& [ep, t] = steps[a][static_cast<std::size_t>(i)];
            sets[a].inputs.col(i) = ep->states.col(t);
            sets[a].targets.col(i).head(n) = ep->states.col(t + 1);
            sets[a].targets(n, i) = ep->rewards[t] / kPayoffScale;
        }
    }
    return sets;
}

std::shared_ptr<rl::ActionModels> fitted_action_models(PluginRegistry& registry, const std::vector<rl::Episode>& episodes,
                                                       int actions) {
    const Index n = episodes.front().observation_dim();
    std::vector<std::shared_ptr<const DifferentiableModel>> models;
    auto sets = transitions(episodes, actions);
    for (int a = 0; a < actions; ++a) {
        ApproximatorSpec spec{n, n + 1, {{"hidden", {15}}, {"epochs", 20}}, derive_seed(kSeed, fmt::format("model/{}", a))};
        auto model = registry.create_approximator("mlp", spec, "ebnn-slopes-bench: action model");
        if (sets[static_cast<std::size_t>(a)].size() > 0) model->fit(sets[static_cast<std::size_t>(a)]);
        models.push_back(std::move(model));
    }
    return std::make_shared<rl::ActionModels>(std::move(models), n, kPayoffScale);
}

/// Q of `plugin`, each action fitted once on the Eq. 4 targets of the
/// episodes under Q = 0 (so every action with data is fitted).
rl::QFunction fitted_q(PluginRegistry& registry, const std::string& plugin, const std::vector<rl::Episode>& episodes,
                       int actions) {
    const Index n = episodes.front().observation_dim();
    const nlohmann::json params = plugin == "mlp" ? nlohmann::json{{"hidden", {8}}, {"epochs", 20}}
                                                  : nlohmann::json{{"neighbors", 3}};
    std::vector<std::shared_ptr<Approximator>> nets;
    for (int a = 0; a < actions; ++a)
        nets.push_back(registry.create_approximator(
            plugin, {n, 1, params, derive_seed(kSeed, fmt::format("q/{}", a))}, "ebnn-slopes-bench: Q"));
    rl::QFunction q(std::move(nets), 100.0, "plugin '" + plugin + "'");
    q.set_bounds(-100.0, 100.0);  // as the learner does
    std::vector<std::vector<double>> y(static_cast<std::size_t>(actions));
    std::vector<std::vector<Vector>> xs(static_cast<std::size_t>(actions));
    for (const auto& ep : episodes) {
        const Vector targets = rl::td_targets(ep, rl::episode_q_values(ep, q), kTd);
        for (Index t = 0; t < ep.length(); ++t) {
            const auto a = static_cast<std::size_t>(ep.actions[static_cast<std::size_t>(t)]);
            xs[a].push_back(ep.states.col(t));
            y[a].push_back(targets[t]);
        }
    }
    for (int a = 0; a < actions; ++a) {
        const auto& x = xs[static_cast<std::size_t>(a)];
        if (x.empty()) continue;
        TrainingSet set;
        set.inputs.resize(n, static_cast<Index>(x.size()));
        set.targets.resize(1, static_cast<Index>(x.size()));
        for (std::size_t i = 0; i < x.size(); ++i) {
            set.inputs.col(static_cast<Index>(i)) = x[i];
            set.targets(0, static_cast<Index>(i)) = y[static_cast<std::size_t>(a)][i];
        }
        q.fit(a, std::move(set));
    }
    return q;
}

struct Row {
    std::string world, q, op;
    long steps = 0;
    Measurement m;
};

int run(int argc, char** argv) {
    CLI::App app{"ebnn-slopes-bench: time Eq. 7 slopes (rl::td_slopes) on recorded episodes"};
    std::string csv_file, filter, clock = "cpu";
    std::vector<std::string> plugin_path;
    double seconds = 0.5;
    int episodes = 100;
    app.add_option("--seconds", seconds, "Timed seconds per cell")->check(CLI::PositiveNumber);
    app.add_option("--episodes", episodes, "Random-policy episodes per world")->check(CLI::Range(1, 1000000));
    app.add_option("--clock", clock, "cpu: process CPU time (default; ignores other jobs' load), wall: wall time")
        ->check(CLI::IsMember({"cpu", "wall"}));
    app.add_option("--filter", filter, "Only cells whose 'world/q/op' contains this text");
    app.add_option("--csv", csv_file, "Also write the rows as CSV to this file");
    app.add_option("--plugin-path", plugin_path, "Extra folders to search for plugins first");
    CLI11_PARSE(app, argc, argv);
    Budget budget;
    budget.seconds = seconds;
    budget.clock = clock == "wall" ? Clock::wall : Clock::cpu;

    std::vector<std::filesystem::path> dirs(plugin_path.begin(), plugin_path.end());
    PluginRegistry registry(dirs);
    std::ofstream csv;
    if (!csv_file.empty()) {
        csv.open(csv_file);
        if (!csv) throw ConfigError("cannot write " + csv_file);
        csv << "world,q,op,steps,ns_per_step,min_ns_per_step,samples\n";
    }
    std::cout << fmt::format("ebnn-slopes-bench: {} random-policy episodes per world, {:.3g} {} s per cell\n",
                             episodes, seconds, clock);
    std::cout << fmt::format("{:<10} {:<8} {:<12} {:>7} {:>12} {:>12} {:>8}\n", "world", "q", "op", "steps",
                             "ns/step", "min ns/step", "samples");
    for (const std::string world : {"simworld", "xavier"}) {
        std::vector<std::string> cells;
        for (const std::string q : {"nearest", "mlp"})
            for (const std::string op : {"td_slopes", "step_errors"}) cells.push_back(world + "/" + q + "/" + op);
        if (!filter.empty() && std::none_of(cells.begin(), cells.end(),
                                            [&](const std::string& c) { return c.find(filter) != std::string::npos; }))
            continue;
        const auto env = registry.create_environment(world, nlohmann::json::object(), "ebnn-slopes-bench");
        auto eps = random_episodes(*env, episodes);
        const auto models = fitted_action_models(registry, eps, env->action_count());
        long steps = 0;
        for (const auto& ep : eps) steps += ep.length();
        for (const std::string qname : {"nearest", "mlp"}) {
            const rl::QFunction q = fitted_q(registry, qname, eps, env->action_count());
            std::vector<Matrix> values;
            for (const auto& ep : eps) values.push_back(rl::episode_q_values(ep, q));
            for (const std::string op : {"td_slopes", "step_errors"}) {
                const std::string key = world + "/" + qname + "/" + op;
                if (!filter.empty() && key.find(filter) == std::string::npos) continue;
                double sink = 0.0;  // keeps the results observable
                Measurement m;
                if (op == "td_slopes")
                    m = measure([&] {
                        for (std::size_t i = 0; i < eps.size(); ++i)
                            sink += rl::td_slopes(eps[i], values[i], q, *models, kTd)(0, 0);
                    }, steps, budget);
                else
                    m = measure([&] {
                        for (auto& ep : eps) {
                            rl::record_step_errors(ep, *models);
                            sink += ep.step_errors[0];
                        }
                    }, steps, budget);
                if (!std::isfinite(sink)) throw NumericalError(key + ": a result is not finite");
                const Row r{world, qname, op, steps, m};
                std::cout << fmt::format("{:<10} {:<8} {:<12} {:>7} {:>12.1f} {:>12.1f} {:>8}\n", r.world, r.q, r.op,
                                         r.steps, r.m.median_ns, r.m.min_ns, r.m.samples)
                          << std::flush;
                if (csv)
                    csv << fmt::format("{},{},{},{},{:.3f},{:.3f},{}\n", r.world, r.q, r.op, r.steps, r.m.median_ns,
                                       r.m.min_ns, r.m.samples)
                        << std::flush;
            }
        }
    }
    return 0;
}

}  // namespace
}  // namespace ebnn::bench

int main(int argc, char** argv) { return ebnn::bench::guarded_main("ebnn-slopes-bench", ebnn::bench::run, argc, argv); }
