#include "ebnn/experiment/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/files.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/learner.hpp"
#include "ebnn/version.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kStreams[] = {"env", "exploration", "init", "test_starts", "domain_theory"};

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

json arbitration_block(const json& a) {
    json out = {{"policy", a.at("policy")}};
    if (a["policy"] == "lob*") out["delta_max"] = a.at("delta_max");
    if (a["policy"] == "static") out["alpha"] = a.at("alpha");
    return out;
}

double mean_of(const std::vector<EpisodeRecord>& e, std::size_t from, double EpisodeRecord::*field) {
    if (from >= e.size()) return 0.0;
    double sum = 0.0;
    for (std::size_t i = from; i < e.size(); ++i) sum += e[i].*field;
    return sum / static_cast<double>(e.size() - from);
}

json run_summary(const RunResult& r) {
    const std::size_t last = r.episodes.size() > 10 ? r.episodes.size() - 10 : 0;
    json out = {{"seed", r.seed},
            {"mean_test_success", mean_of(r.episodes, 0, &EpisodeRecord::test_success)},
            {"final_test_success", mean_of(r.episodes, last, &EpisodeRecord::test_success)},
            {"final_test_mean_steps", mean_of(r.episodes, last, &EpisodeRecord::test_mean_steps)},
            {"mean_alpha", mean_of(r.episodes, 0, &EpisodeRecord::mean_alpha)},
            {"domain_theory_rms", r.domain_theory_rms >= 0 ? json(r.domain_theory_rms) : json()},
            {"domain_theory", r.domain_theory_dir},
            {"seconds", r.seconds}};
    if (!r.conditions.empty()) {
        json conditions = json::array();
        for (const auto& c : r.conditions)
            conditions.push_back(
                {{"name", c.name}, {"test_success", c.test_success}, {"test_mean_steps", c.test_mean_steps}});
        out["conditions"] = conditions;
    }
    return out;
}

// Per condition of one variant: the mean over its runs (config order).
json condition_means(const std::vector<const RunResult*>& runs) {
    json out = json::array();
    if (runs.empty() || runs.front()->conditions.empty()) return out;
    for (std::size_t k = 0; k < runs.front()->conditions.size(); ++k) {
        double success = 0, steps = 0;
        for (const auto* r : runs) success += r->conditions[k].test_success, steps += r->conditions[k].test_mean_steps;
        const double n = static_cast<double>(runs.size());
        out.push_back({{"name", runs.front()->conditions[k].name},
                       {"runs", runs.size()},
                       {"test_success", success / n},
                       {"test_mean_steps", steps / n}});
    }
    return out;
}

json make_summary(const ExperimentConfig& config, const std::vector<RunResult>& runs, double total_seconds,
                  int threads) {
    json variants = json::array();
    for (const auto& v : config.variants) {
        json per_run = json::array();
        double sums[5] = {0, 0, 0, 0, 0}, rms = 0, secs = 0;
        int n = 0, n_rms = 0;
        std::vector<const RunResult*> own;
        for (const auto& r : runs) {
            if (r.variant != v.name) continue;
            own.push_back(&r);
            const json s = run_summary(r);
            per_run.push_back(s);
            sums[0] += s["mean_test_success"].get<double>();
            sums[1] += s["final_test_success"].get<double>();
            sums[2] += s["final_test_mean_steps"].get<double>();
            sums[3] += s["mean_alpha"].get<double>();
            if (r.domain_theory_rms >= 0) rms += r.domain_theory_rms, ++n_rms;
            secs += r.seconds;
            ++n;
        }
        const double d = n > 0 ? n : 1;
        json entry = {{"name", v.name},
                            {"arbitration", make_arbitration(arbitration_block(v.config["arbitration"]))->describe()},
                            {"q_function", v.config["q_function"]["plugin"]},
                            {"episodes", v.config["learner"]["episodes"]},
                            {"runs", n},
                            {"mean_test_success", sums[0] / d},
                            {"final_test_success", sums[1] / d},
                            {"final_test_mean_steps", sums[2] / d},
                            {"mean_alpha", sums[3] / d},
                            {"domain_theory_rms", n_rms > 0 ? json(rms / n_rms) : json()},
                            {"seconds", secs},
                            {"per_run", per_run}};
        if (const json means = condition_means(own); !means.empty()) entry["conditions"] = means;
        variants.push_back(entry);
    }
    return {{"experiment", config.name},
            {"config", config.file.string()},
            {"measures",
             {{"mean_test_success", "test success probability (20 fixed starts) averaged over all episodes: "
                                    "the paper's cumulative success over the first episodes, divided by their number"},
              {"final_test_success", "test success averaged over the last 10 episodes"},
              {"conditions", "generalization tests: the final greedy policy from the same test starts in each "
                             "test world (evaluation.conditions; 'training': the training world), mean over runs"}}},
            {"threads", threads},
            {"seconds", total_seconds},
            {"variants", variants}};
}

std::string csv_row(const EpisodeRecord& e, bool with_seconds) {
    std::string row = fmt::format("{},{},{},{},{},{}", e.episode, e.steps, e.total_reward, e.test_success,
                                  e.test_mean_steps, e.mean_alpha);
    if (with_seconds) row += fmt::format(",{:.4f}", e.seconds);
    return row;
}

constexpr const char* kCsvHeader = "episode,steps,return,test_success,test_mean_steps,mean_alpha";

}  // namespace

json seed_streams(std::uint64_t root) {
    json streams = json::object();
    for (const char* name : kStreams) streams[name] = derive_seed(root, name);
    return {{"root", root}, {"streams", streams}};
}

std::string conditions_csv(const std::vector<RunResult>& runs) {
    std::string out = "variant,seed,condition,test_success,test_mean_steps\n";
    for (const auto& r : runs)
        for (const auto& c : r.conditions)
            out += fmt::format("\"{}\",{},\"{}\",{},{}\n", r.variant, r.seed, c.name, c.test_success, c.test_mean_steps);
    return out;
}

std::string episodes_csv(const RunResult& run, bool with_seconds) {
    std::string out = std::string(kCsvHeader) + (with_seconds ? ",seconds\n" : "\n");
    for (const auto& e : run.episodes) out += csv_row(e, with_seconds) + "\n";
    return out;
}

RunResult run_single(const ExperimentConfig& config, const Variant& variant, std::uint64_t seed,
                     PluginRegistry& registry, DomainTheoryCache& cache,
                     const std::function<void(const RunResult&, const EpisodeRecord&)>& on_episode) {
    const auto t_run = Clock::now();
    const json& c = variant.config;
    const std::string at = config.label + ": ";
    RunResult result;
    result.variant = variant.name;
    result.seed = seed;

    const auto env_plugin = c["environment"]["plugin"].get<std::string>();
    const auto env = registry.create_environment(env_plugin, c["environment"]["params"],
                                                 at + variant.origin.at("environment") + "/params");
    const Index n = env->observation_dim();
    const int A = env->action_count();

    const std::string q_plugin = c["q_function"]["plugin"].get<std::string>();
    std::vector<std::shared_ptr<Approximator>> q_models;
    for (int a = 0; a < A; ++a)
        q_models.push_back(registry.create_approximator(q_plugin, q_function_spec(variant, n, a, seed),
                                                        at + variant.origin.at("q_function") + "/params"));
    rl::QFunction q(std::move(q_models), c["learner"]["q_scale"].get<double>(), "Q plugin '" + q_plugin + "'");

    std::shared_ptr<const rl::ActionModels> models;
    if (variant.uses_domain_theory()) {
        const json& dt = c["domain_theory"];
        DomainTheory theory;
        if (const auto path = dt["path"].get<std::string>(); !path.empty()) {
            const DomainTheoryExpectation expected{env_plugin, c["environment"]["params"], n, A};
            theory = load_domain_theory(path, registry, expected, at + variant.origin.at("domain_theory") + "/path");
        } else {
            theory = cache.get(DomainTheorySettings::from_config(c, seed));
        }
        models = theory.models;
        result.domain_theory_rms = theory.test_rms;
        result.domain_theory_dir = theory.dir.string();
    }
    const auto arbitration = make_arbitration(arbitration_block(c["arbitration"]),
                                              at + variant.origin.at("arbitration"));
    const RunSettings run = run_settings(variant, config.label);
    const rl::LearnerSettings& settings = run.learner;
    rl::Learner learner(*env, std::move(q), models, *arbitration, settings, derive_seed(seed, "exploration"));

    std::vector<std::uint64_t> test_starts;
    Rng test_rng(derive_seed(seed, "test_starts"));
    for (int i = 0; i < run.test_starts; ++i) test_starts.push_back(test_rng.next());
    Rng env_rng(derive_seed(seed, "env"));

    for (int e = 1; e <= run.episodes; ++e) {
        const auto t0 = Clock::now();
        const auto outcome = learner.explore(env_rng.next());
        const auto stats = learner.replay();
        const auto eval = rl::evaluate_greedy(*env, learner.q(), test_starts, settings.max_steps,
                                              settings.success_reward);
        EpisodeRecord rec;
        rec.episode = e;
        rec.steps = outcome.steps;
        rec.total_reward = outcome.total_reward;
        rec.test_success = eval.success_rate;
        rec.test_mean_steps = eval.mean_steps;
        rec.mean_alpha = stats.mean_alpha;
        rec.seconds = seconds_since(t0);
        result.episodes.push_back(rec);
        if (on_episode) on_episode(result, rec);
    }

    // Generalization tests: the final greedy policy in each test world, from
    // the same starts. The training world's numbers are the last episode's
    // evaluation (the same policy and starts), so they are copied, not re-run.
    const json& conditions = c["evaluation"]["conditions"];
    if (!conditions.empty()) {
        const auto& last = result.episodes.back();
        result.conditions.push_back({"training", last.test_success, last.test_mean_steps});
        for (std::size_t k = 0; k < conditions.size(); ++k) {
            const auto test_env = registry.create_environment(
                env_plugin, conditions[k]["params"],
                at + variant.origin_of("evaluation", "conditions") + "/" + std::to_string(k) + "/params");
            const auto eval = rl::evaluate_greedy(*test_env, learner.q(), test_starts, settings.max_steps,
                                                  settings.success_reward);
            result.conditions.push_back(
                {conditions[k]["name"].get<std::string>(), eval.success_rate, eval.mean_steps});
        }
    }
    result.seconds = seconds_since(t_run);
    return result;
}

ExperimentResult run_experiment(const ExperimentConfig& config, PluginRegistry& registry,
                                const RunOptions& options) {
    const auto t0 = Clock::now();
    const auto seeds = options.seeds.empty() ? config.seeds : options.seeds;
    const int threads = options.threads > 0 ? options.threads : config.threads;
    const bool write = !options.out_dir.empty();

    fs::path cache_root = config.resolved["domain_theory"]["cache_dir"].get<std::string>();
    fs::path out_abs = fs::absolute(options.out_dir).lexically_normal();
    if (out_abs.filename().empty()) out_abs = out_abs.parent_path();  // "runs/x/"
    if (cache_root.empty())
        cache_root = write ? out_abs.parent_path() / "domain-theory-cache"
                           : fs::temp_directory_path() / "ebnn-domain-theory-cache";
    DomainTheoryCache cache(cache_root, registry);

    // The run folder first (its errors name it), then the cache folder: one
    // that cannot be made (a file in the way) fails before anything is
    // written, and takes the run folder it just made with it.
    const bool out_existed = write && fs::exists(options.out_dir);
    if (write) fs::create_directories(options.out_dir / "runs");
    const bool trains = std::any_of(config.variants.begin(), config.variants.end(), [](const Variant& v) {
        return v.uses_domain_theory() && v.config["domain_theory"]["path"].get<std::string>().empty();
    });
    if (trains) {
        std::error_code error;
        fs::create_directories(cache_root, error);
        if (error || !fs::is_directory(cache_root)) {
            if (write && !out_existed) fs::remove_all(options.out_dir);
            throw Error(cache_root.string() + ": cannot use as the domain-theory cache folder: " +
                        (error ? error.message() : "not a directory"));
        }
    }

    if (write) {
        json resolved = config.resolved;
        resolved["seeds"] = seeds;
        resolved["threads"] = threads;
        write_file_atomically(options.out_dir / "config.resolved.json", resolved.dump(2) + "\n");
        json plugins = json::array();
        std::vector<std::string> names{config.resolved["environment"]["plugin"].get<std::string>()};
        for (const auto& v : config.variants) {
            names.push_back(v.config["q_function"]["plugin"].get<std::string>());
            if (v.uses_domain_theory() && v.config["domain_theory"]["path"].get<std::string>().empty())
                names.push_back(v.config["domain_theory"]["plugin"].get<std::string>());
        }
        std::sort(names.begin(), names.end());
        names.erase(std::unique(names.begin(), names.end()), names.end());
        for (const auto& name : names) {
            const auto& info = registry.info(name);
            plugins.push_back({{"name", info.name},
                               {"kind", to_string(info.kind)},
                               {"version", info.version},
                               {"api_version", info.api_version},
                               {"file", info.file.string()}});
        }
        write_file_atomically(options.out_dir / "versions.json",
                              json{{"ebnn", kVersion}, {"plugin_api", kPluginApiVersion}, {"plugins", plugins}}.dump(2) +
                                  "\n");
        json seed_list = json::array();
        for (auto s : seeds) seed_list.push_back(seed_streams(s));
        write_file_atomically(options.out_dir / "seeds.json", seed_list.dump(2) + "\n");
    }

    struct Job {
        const Variant* variant;
        std::uint64_t seed;
    };
    std::vector<Job> jobs;
    for (const auto& v : config.variants)
        for (auto s : seeds) jobs.push_back({&v, s});
    std::vector<RunResult> results(jobs.size());
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
    std::mutex mutex;
    auto worker = [&] {
        for (std::size_t i; !failed && (i = next++) < jobs.size();) {
            try {
                const auto& job = jobs[i];
                const int episodes = run_settings(*job.variant, config.label).episodes;
                results[i] = run_single(config, *job.variant, job.seed, registry, cache,
                                        [&](const RunResult& r, const EpisodeRecord& rec) {
                                            if (!options.progress) return;
                                            std::lock_guard lock(mutex);
                                            options.progress(r, rec, episodes);
                                        });
                if (write)
                    write_file_atomically(options.out_dir / "runs" /
                                              fmt::format("{}-seed{}.csv", slug(job.variant->name), job.seed),
                                          episodes_csv(results[i]));
            } catch (...) {
                std::lock_guard lock(mutex);
                if (!error) error = std::current_exception();
                failed = true;
            }
        }
    };
    std::vector<std::thread> pool;
    const int workers = std::max(1, std::min<int>(threads, static_cast<int>(jobs.size())));
    for (int t = 1; t < workers; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);

    ExperimentResult out;
    out.runs = std::move(results);
    out.summary = make_summary(config, out.runs, seconds_since(t0), threads);
    if (write) {
        std::string csv = std::string("variant,seed,") + kCsvHeader + ",seconds\n";
        for (const auto& r : out.runs)
            for (const auto& e : r.episodes) csv += fmt::format("\"{}\",{},{}\n", r.variant, r.seed, csv_row(e, true));
        write_file_atomically(options.out_dir / "episodes.csv", csv);
        if (std::any_of(out.runs.begin(), out.runs.end(), [](const RunResult& r) { return !r.conditions.empty(); }))
            write_file_atomically(options.out_dir / "conditions.csv", conditions_csv(out.runs));
        write_file_atomically(options.out_dir / "summary.json", out.summary.dump(2) + "\n");
    }
    return out;
}

std::string format_summary(const json& summary) {
    std::string out = fmt::format("experiment {}: {:.1f} s\n", summary.value("experiment", std::string()),
                                  summary.value("seconds", 0.0));
    out += fmt::format("  {:<28} {:>4} {:>8} {:>13} {:>14} {:>11} {:>10} {:>8} {:>9}\n", "variant", "runs",
                       "episodes", "mean success", "final success", "final steps", "mean alpha", "DT rms", "time");
    for (const auto& v : summary["variants"]) {
        const std::string rms =
            v["domain_theory_rms"].is_null() ? "-" : fmt::format("{:.4f}", v["domain_theory_rms"].get<double>());
        out += fmt::format("  {:<28} {:>4} {:>8} {:>13.3f} {:>14.3f} {:>11.1f} {:>10.3f} {:>8} {:>8.1f}s\n",
                           v["name"].get<std::string>(), v["runs"].get<int>(), v["episodes"].get<int>(),
                           v["mean_test_success"].get<double>(), v["final_test_success"].get<double>(),
                           v["final_test_mean_steps"].get<double>(), v["mean_alpha"].get<double>(), rms,
                           v["seconds"].get<double>());
    }
    out += "  mean success: test success (fixed test starts) averaged over all episodes; final: last 10 episodes\n";

    // Generalization tests: variant x condition, mean test success over the
    // runs; conditions are numbered (names are long) with a legend.
    std::vector<std::string> names;
    for (const auto& v : summary["variants"])
        for (const auto& c : v.value("conditions", json::array()))
            if (std::find(names.begin(), names.end(), c["name"].get<std::string>()) == names.end())
                names.push_back(c["name"].get<std::string>());
    if (names.empty()) return out;
    out += "test conditions: final greedy policy, test success (mean over runs)\n";
    for (std::size_t k = 0; k < names.size(); ++k) out += fmt::format("  c{:<3} {}\n", k, names[k]);
    std::size_t width = 28;
    for (const auto& v : summary["variants"]) width = std::max(width, v["name"].get<std::string>().size());
    out += fmt::format("  {:<{}}", "variant", width);
    for (std::size_t k = 0; k < names.size(); ++k) out += fmt::format(" {:>6}", fmt::format("c{}", k));
    out += "\n";
    for (const auto& v : summary["variants"]) {
        out += fmt::format("  {:<{}}", v["name"].get<std::string>(), width);
        const json conditions = v.value("conditions", json::array());
        for (const auto& name : names) {
            std::string cell = "-";
            for (const auto& c : conditions)
                if (c["name"] == name) cell = fmt::format("{:.3f}", c["test_success"].get<double>());
            out += fmt::format(" {:>6}", cell);
        }
        out += "\n";
    }
    return out;
}

}  // namespace ebnn::experiment
