// ebnn-paper-generalize: the paper's Xavier generalization tests (Sec. 4.2):
// learn in one world, then test the greedy policy in changed worlds (marker
// moved only at test time, large obstacles never seen in training).
//
// `ebnn run` trains and tests in the same environment and keeps no Q after a
// run, so this tool repeats its training loop (same seed streams, so the
// training part equals `ebnn run` of the same config) and, after the last
// episode, evaluates each (variant, seed) under every test condition.
//
//   ebnn-paper-generalize EXPERIMENT.json CONDITIONS.json OUT.csv [--threads N] [--seeds a,b,...]
//
// CONDITIONS.json: {"conditions": [{"name": "...", "params": {...}}, ...]};
// "params" replace the environment's params at test time (validated by the
// environment plugin; same plugin as training). Condition "training" (the
// training world) is always evaluated first. The action models are those of
// the training world: nothing about the test worlds is known while learning.
#include <atomic>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/learner.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using namespace ebnn;

struct Condition {
    std::string name;
    json params;
};

// Mirrors the runner's (file-local) translation of the learner block.
rl::LearnerSettings learner_settings(const json& l) {
    rl::LearnerSettings s;
    s.td.gamma = l.at("gamma").get<double>();
    s.td.lambda = l.at("lambda").get<double>();
    s.slope_clip = l.at("slope_clip").get<double>();
    s.max_steps = l.at("max_steps").get<int>();
    s.delta_mode = l.at("delta") == "chain" ? rl::DeltaMode::chain : rl::DeltaMode::step;
    s.success_reward = l.at("success_reward").get<double>();
    s.q_min = l.at("q_bounds").at(0).get<double>();
    s.q_max = l.at("q_bounds").at(1).get<double>();
    s.exploration = rl::ExplorationSettings::from_json(l.at("exploration"));
    return s;
}

json arbitration_block(const json& a) {
    json out = {{"policy", a.at("policy")}};
    if (a["policy"] == "lob*") out["delta_max"] = a.at("delta_max");
    if (a["policy"] == "static") out["alpha"] = a.at("alpha");
    return out;
}

// One (variant, seed): train as `ebnn run` does, then one CSV row per condition.
std::string run_one(const experiment::Variant& v, std::uint64_t seed, const std::vector<Condition>& conditions,
                    PluginRegistry& registry, experiment::DomainTheoryCache& cache) {
    const json& c = v.config;
    const auto env_plugin = c["environment"]["plugin"].get<std::string>();
    const auto env = registry.create_environment(env_plugin, c["environment"]["params"]);
    const Index n = env->observation_dim();
    const int A = env->action_count();

    const auto init_seed = derive_seed(seed, "init");
    std::vector<std::shared_ptr<Approximator>> q_models;
    for (int a = 0; a < A; ++a) {
        ApproximatorSpec spec;
        spec.input_dim = n;
        spec.output_dim = 1;
        spec.params = c["q_function"]["params"];
        spec.seed = derive_seed(init_seed, fmt::format("q/{}", a));
        q_models.push_back(registry.create_approximator(c["q_function"]["plugin"].get<std::string>(), spec));
    }
    rl::QFunction q(std::move(q_models), c["learner"]["q_scale"].get<double>());

    std::shared_ptr<const rl::ActionModels> models;
    if (v.uses_domain_theory()) {
        const json& dt = c["domain_theory"];
        if (!dt["path"].get<std::string>().empty())
            throw ConfigError(v.name + ": domain_theory/path is not supported by this tool; use the cache");
        experiment::DomainTheorySettings s;
        s.env_plugin = env_plugin;
        s.env_params = c["environment"]["params"];
        s.plugin = dt["plugin"].get<std::string>();
        s.params = dt["params"];
        s.examples_per_action = dt["examples_per_action"].get<int>();
        s.test_examples_per_action = dt["test_examples_per_action"].get<int>();
        s.walk_length = dt["walk_length"].get<int>();
        s.payoff_scale = dt["payoff_scale"].get<double>();
        s.seed = derive_seed(seed, "domain_theory");
        models = cache.get(s).models;
    }
    const auto arbitration = make_arbitration(arbitration_block(c["arbitration"]));
    const auto settings = learner_settings(c["learner"]);
    rl::Learner learner(*env, std::move(q), models, *arbitration, settings, derive_seed(seed, "exploration"));

    std::vector<std::uint64_t> test_starts;
    Rng test_rng(derive_seed(seed, "test_starts"));
    for (int i = 0; i < c["evaluation"]["test_starts"].get<int>(); ++i) test_starts.push_back(test_rng.next());
    Rng env_rng(derive_seed(seed, "env"));
    const int episodes = c["learner"]["episodes"].get<int>();
    for (int e = 1; e <= episodes; ++e) {
        learner.explore(env_rng.next());
        learner.replay();
    }

    std::string rows;
    for (const auto& cond : conditions) {
        const auto test_env =
            cond.name == "training" ? env : registry.create_environment(env_plugin, cond.params, cond.name);
        const auto eval =
            rl::evaluate_greedy(*test_env, learner.q(), test_starts, settings.max_steps, settings.success_reward);
        rows += fmt::format("\"{}\",{},\"{}\",{},{}\n", v.name, seed, cond.name, eval.success_rate, eval.mean_steps);
    }
    return rows;
}

std::vector<Condition> load_conditions(const fs::path& file, const json& train_params) {
    const json doc = load_json_file(file);
    if (!doc.is_object() || !doc.contains("conditions") || !doc["conditions"].is_array())
        throw ConfigError(file.string() + ": expected an object with an array \"conditions\"");
    std::vector<Condition> out{{"training", train_params}};
    for (std::size_t i = 0; i < doc["conditions"].size(); ++i) {
        const json& c = doc["conditions"][i];
        const std::string at = fmt::format("{}: /conditions/{}", file.string(), i);
        if (!c.is_object() || !c.contains("name") || !c["name"].is_string() || !c.contains("params") ||
            !c["params"].is_object())
            throw ConfigError(at + ": expected {\"name\": string, \"params\": object}");
        out.push_back({c["name"].get<std::string>(), c["params"]});
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    int threads = 1;
    std::vector<std::uint64_t> seeds;  // empty: the config's
    for (std::size_t i = 0; i + 1 < args.size();) {
        if (args[i] == "--threads") {
            threads = std::max(1, std::atoi(args[i + 1].c_str()));
        } else if (args[i] == "--seeds") {
            std::stringstream list(args[i + 1]);
            for (std::string part; std::getline(list, part, ',');)
                if (!part.empty()) seeds.push_back(std::stoull(part));
        } else {
            ++i;
            continue;
        }
        args.erase(args.begin() + static_cast<long>(i), args.begin() + static_cast<long>(i) + 2);
    }
    if (args.size() != 3) {
        std::cerr << "usage: ebnn-paper-generalize EXPERIMENT.json CONDITIONS.json OUT.csv [--threads N] "
                     "[--seeds a,b,...]\n";
        return 2;
    }
    try {
        PluginRegistry registry;
        const auto config = experiment::load_experiment(args[0], registry);
        auto conditions = load_conditions(args[1], config.resolved["environment"]["params"]);
        // Check every test world before spending time on training.
        const auto env_plugin = config.resolved["environment"]["plugin"].get<std::string>();
        for (std::size_t i = 1; i < conditions.size(); ++i)
            conditions[i].params = registry.resolve_params(
                env_plugin, conditions[i].params, fmt::format("{}: /conditions/{}/params", args[1], i - 1));
        const fs::path out = args[2];
        fs::path cache_root = config.resolved["domain_theory"]["cache_dir"].get<std::string>();
        if (cache_root.empty()) cache_root = fs::absolute(out).parent_path() / "domain-theory-cache";
        experiment::DomainTheoryCache cache(cache_root, registry);

        struct Job {
            const experiment::Variant* variant;
            std::uint64_t seed;
        };
        std::vector<Job> jobs;
        for (const auto& v : config.variants)
            for (auto s : seeds.empty() ? config.seeds : seeds) jobs.push_back({&v, s});
        std::vector<std::string> rows(jobs.size());
        std::atomic<std::size_t> next{0};
        std::exception_ptr error;
        std::mutex mutex;
        auto worker = [&] {
            for (std::size_t i; (i = next++) < jobs.size();) {
                try {
                    rows[i] = run_one(*jobs[i].variant, jobs[i].seed, conditions, registry, cache);
                    std::lock_guard lock(mutex);
                    std::cout << rows[i] << std::flush;
                } catch (...) {
                    std::lock_guard lock(mutex);
                    if (!error) error = std::current_exception();
                }
            }
        };
        std::vector<std::thread> pool;
        for (int t = 1; t < std::min<int>(threads, static_cast<int>(jobs.size())); ++t) pool.emplace_back(worker);
        worker();
        for (auto& t : pool) t.join();
        if (error) std::rethrow_exception(error);
        std::string csv = "variant,seed,condition,test_success,test_mean_steps\n";
        for (const auto& r : rows) csv += r;
        fs::create_directories(fs::absolute(out).parent_path());
        write_file_atomically(out, csv);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "ebnn-paper-generalize: " << e.what() << "\n";
        return 1;
    }
}
