#include "ebnn/experiment/runner.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <thread>

#include <fmt/format.h>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/experiment/run_folder.hpp"
#include "ebnn/experiment/saved_q.hpp"
#include "ebnn/experiment/slope_diagnostics.hpp"
#include "ebnn/experiment/thread_scheduler.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/exploration_diagnostics.hpp"
#include "ebnn/rl/learner.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---- build the run --------------------------------------------------------

/// Everything one run builds from the plan before it trains. The learner
/// keeps references to the environment and the arbitration policy: both
/// are held by pointer, so they stay where the learner saw them.
struct BuiltRun {
    std::shared_ptr<Environment> env;
    std::unique_ptr<ArbitrationPolicy> arbitration;
    std::unique_ptr<rl::Learner> learner;
    std::vector<std::uint64_t> test_starts;
    std::shared_ptr<SlopeTable> slopes;  ///< diagnostics: the learner's slope records
};

rl::QFunction build_q_function(const ExperimentPlan& plan, const VariantPlan& variant, std::uint64_t seed,
                               PluginRegistry& registry) {
    const PluginChoice& q = variant.q_function;
    std::vector<std::shared_ptr<Approximator>> models;
    for (int a = 0; a < plan.action_count; ++a)
        models.push_back(registry.create_approximator(q.plugin, q_function_spec(q, plan.observation_dim, a, seed),
                                                      q.params_at));
    return rl::QFunction(std::move(models), variant.q_scale, "Q plugin '" + q.plugin + "'");
}

/// The variant's action models (null for induction), noted in `result`.
std::shared_ptr<const rl::ActionModels> action_models(const ExperimentPlan& plan, const VariantPlan& variant,
                                                      std::uint64_t seed, PluginRegistry& registry,
                                                      DomainTheoryCache& cache, RunResult& result,
                                                      const MessageSink& message) {
    const DomainTheoryPlan& dt = variant.domain_theory;
    StoredActionModels stored;
    if (dt.source == DomainTheoryPlan::Source::none) return nullptr;
    if (dt.source == DomainTheoryPlan::Source::saved)
        stored = load_domain_theory(dt.saved_dir, registry, plan.domain_theory_fit(dt), dt.path_at);
    else {
        // Training takes long (thousands of examples per action): say so, once it is done too.
        const auto t0 = Clock::now();
        if (message) message(fmt::format("domain theory for {} seed {}: loading from the cache or training ({})",
                                         variant.name, seed, dt.training.plugin));
        stored = cache.get(dt.for_run(seed));
        if (message && stored.trained_now)
            message(fmt::format("domain theory for {} seed {}: trained in {:.1f} s, test RMS {:.4f}", variant.name,
                                seed, seconds_since(t0), stored.test_rms));
    }
    result.domain_theory_rms = stored.test_rms;
    result.domain_theory_dir = stored.dir.string();
    return stored.models;
}

}  // namespace

std::vector<std::uint64_t> test_starts(int count, std::uint64_t seed) {
    std::vector<std::uint64_t> starts;
    Rng rng(derive_seed(seed, "test_starts"));
    for (int i = 0; i < count; ++i) starts.push_back(rng.next());
    return starts;
}

namespace {

void build_run(BuiltRun& run, const ExperimentPlan& plan, const VariantPlan& variant, std::uint64_t seed,
               PluginRegistry& registry, DomainTheoryCache& cache, RunResult& result, const MessageSink& message) {
    run.env = registry.create_environment(plan.environment.plugin, plan.environment.params,
                                          plan.environment.params_at);
    rl::QFunction q = build_q_function(plan, variant, seed, registry);
    auto models = action_models(plan, variant, seed, registry, cache, result, message);
    run.arbitration = make_arbitration(variant.arbitration, variant.arbitration_at);
    run.learner = std::make_unique<rl::Learner>(*run.env, std::move(q), std::move(models), *run.arbitration,
                                                variant.learner, derive_seed(seed, "exploration"));
    if (plan.diagnostics.slopes && variant.uses_domain_theory()) {
        run.slopes = std::make_shared<SlopeTable>();
        run.learner->observe_slopes([table = run.slopes](const rl::SlopeRecord& r) { table->add(r); },
                                    plan.diagnostics.every);
    }
    run.test_starts = test_starts(variant.evaluation.test_starts, seed);
}

// ---- train ----------------------------------------------------------------

rl::Evaluation evaluate(Environment& world, const BuiltRun& run, const rl::LearnerSettings& settings) {
    return rl::evaluate_greedy(world, run.learner->q(), run.test_starts, settings.max_steps, settings.success_reward);
}

/// Explore, replay and evaluate once per episode.
void train(BuiltRun& run, const VariantPlan& variant, std::uint64_t seed, RunResult& result,
           const std::function<void(const RunResult&, const EpisodeRecord&)>& on_episode) {
    Rng env_rng(derive_seed(seed, "env"));
    for (int e = 1; e <= variant.episodes; ++e) {
        const auto t0 = Clock::now();
        const auto outcome = run.learner->explore(env_rng.next());
        // The Q it acted on, before the replay refits it.
        const auto diagnostics =
            rl::diagnose_episode(run.learner->episodes().back(), outcome.success, run.learner->q());
        const auto stats = run.learner->replay();
        const auto eval = evaluate(*run.env, run, variant.learner);
        EpisodeRecord rec;
        rec.episode = e;
        rec.steps = outcome.steps;
        rec.total_reward = outcome.total_reward;
        rec.test_success = eval.success_rate;
        rec.test_mean_steps = eval.mean_steps;
        rec.mean_alpha = stats.mean_alpha;
        rec.seconds = seconds_since(t0);
        rec.exploration = diagnostics;
        result.episodes.push_back(rec);
        if (on_episode) on_episode(result, rec);
    }
}

// ---- report ---------------------------------------------------------------

/// Generalization tests: the final greedy policy in each test world, from
/// the same starts. The training world's numbers are the last episode's
/// evaluation (the same policy and starts), so they are copied, not re-run.
void test_conditions(const BuiltRun& run, const VariantPlan& variant, PluginRegistry& registry,
                     RunResult& result) {
    if (variant.evaluation.conditions.empty()) return;
    const auto& last = result.episodes.back();
    result.conditions.push_back({"training", last.test_success, last.test_mean_steps});
    for (const auto& condition : variant.evaluation.conditions) {
        const PluginChoice& w = condition.world;
        const auto world = registry.create_environment(w.plugin, w.params, w.params_at);
        const auto eval = evaluate(*world, run, variant.learner);
        result.conditions.push_back({condition.name, eval.success_rate, eval.mean_steps});
    }
}

// ---- the experiment -------------------------------------------------------

fs::path cache_root(const ExperimentPlan& plan, const RunOptions& options) {
    if (!plan.cache_dir.empty()) return plan.cache_dir;
    if (options.out_dir.empty()) return fs::temp_directory_path() / "ebnn-domain-theory-cache";
    fs::path out = fs::absolute(options.out_dir).lexically_normal();
    if (out.filename().empty()) out = out.parent_path();  // "runs/x/"
    return out.parent_path() / "domain-theory-cache";
}

// The run folder first (its errors name it), then the cache folder: one
// that cannot be made (a file in the way) fails before anything is
// written, and takes the run folder it just made with it.
void make_folders(const ExperimentPlan& plan, const RunFolder* folder, const fs::path& cache) {
    const bool existed = folder && fs::exists(folder->work);
    if (folder) make_run_folder(*folder);
    if (!plan.trains_domain_theories()) return;
    std::error_code error;
    fs::create_directories(cache, error);
    if (error || !fs::is_directory(cache)) {
        if (folder && (!existed || folder->replaces)) fs::remove_all(folder->work);
        throw Error(cache.string() + ": cannot use as the domain-theory cache folder: " +
                    (error ? error.message() : "not a directory"));
    }
}

// A cheap estimate of a unit's length, for ordering: a trained domain theory
// dominates (Fig. 15's 8192 examples per action take ten times a unit
// without), then the episodes.
std::pair<long long, int> expected_work(const VariantPlan& variant) {
    const auto& dt = variant.domain_theory;
    const long long examples = dt.source == DomainTheoryPlan::Source::trained
                                   ? dt.training.examples_per_action + dt.training.test_examples_per_action
                                   : 0;
    return {examples, variant.episodes};
}

// A unit another process ran, from its files. On a shared file system a file
// another host just renamed into place can stay invisible for a while
// (cached negative lookups), so with several processes a missing unit is
// looked for again for up to a minute.
RunResult read_finished_unit(const fs::path& dir, const Unit& unit, int processes) {
    const auto give_up = Clock::now() + std::chrono::seconds(processes > 1 ? 60 : 0);
    for (;;) {
        if (auto run = read_unit(dir, unit)) return std::move(*run);
        if (Clock::now() >= give_up)
            throw Error((dir / "runs").string() + ": the files of unit " + unit.id() +
                        " are missing, though every process reported its units done");
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
}

}  // namespace

RunResult run_single(const ExperimentPlan& plan, const VariantPlan& variant, std::uint64_t seed,
                     PluginRegistry& registry, DomainTheoryCache& cache,
                     const std::function<void(const RunResult&, const EpisodeRecord&)>& on_episode,
                     const MessageSink& on_message, const TrainedQSink& on_trained) {
    const auto t_run = Clock::now();
    RunResult result;
    result.variant = variant.name;
    result.seed = seed;
    BuiltRun run;
    build_run(run, plan, variant, seed, registry, cache, result, on_message);
    train(run, variant, seed, result, on_episode);
    if (on_trained) on_trained(run.learner->q());
    test_conditions(run, variant, registry, result);
    result.slopes = run.slopes;
    result.seconds = seconds_since(t_run);
    return result;
}

ExperimentResult run_experiment(const ExperimentPlan& plan, PluginRegistry& registry, const RunOptions& options) {
    const auto t0 = Clock::now();
    const auto seeds = options.seeds.empty() ? plan.seeds : options.seeds;
    const int threads = options.threads > 0 ? options.threads : plan.threads;
    ThreadScheduler own_threads(threads);
    UnitScheduler& scheduler = options.scheduler ? *options.scheduler : own_threads;
    const bool write = !options.out_dir.empty();
    const auto units = units_of(plan, seeds);
    const nlohmann::json config = run_config(plan, seeds, threads);
    // Decided by every process from the same files, before any is written.
    RunFolder folder;
    if (write) folder = plan_run_folder(options.out_dir, options.existing, config, units);
    // Every process has decided before the leader makes the folder (else a
    // slow rank would find it and refuse it as an existing run folder).
    if (options.save_q)  // a kept unit without its Q runs again
        std::erase_if(folder.kept, [&](std::size_t i) { return !has_saved_q(saved_q_dir(folder.out, units[i].id())); });
    scheduler.barrier();
    std::vector<bool> kept(units.size(), false);
    for (auto i : folder.kept) kept[i] = true;
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < units.size(); ++i)
        if (!kept[i]) todo.push_back(i);
    // The longest first (the scheduler hands units out in this order), so
    // that no worker is left alone with a long one at the end.
    std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) {
        return expected_work(*units[a].variant) > expected_work(*units[b].variant);
    });

    const fs::path cache_dir = cache_root(plan, options);
    DomainTheoryCache cache(cache_dir, registry);
    if (scheduler.leader()) {
        make_folders(plan, write ? &folder : nullptr, cache_dir);
        if (write) {
            write_run_record(folder.work, config, plan, seeds, registry);
            append_provenance(folder.work, {options.command_line, threads, scheduler.processes(),
                                            plugin_versions(plan, registry)});
            write_status(folder.work, kRunning, units);
        }
    }
    scheduler.barrier();

    long long episodes_to_do = 0;
    for (auto i : todo) episodes_to_do += units[i].variant->episodes;
    if (options.on_start) options.on_start(units.size(), folder.kept.size(), episodes_to_do);
    std::mutex mutex;  // serialises the callbacks, `ran` and the status
    std::vector<std::optional<RunResult>> ran(units.size());
    std::size_t done = folder.kept.size();
    const MessageSink message = [&](const std::string& text) {
        if (!options.on_message) return;
        std::lock_guard lock(mutex);
        options.on_message(text);
    };
    try {
        scheduler.run(todo, [&](std::size_t i) {
            const Unit& unit = units[i];
            auto result = run_single(
                plan, *unit.variant, unit.seed, registry, cache,
                [&](const RunResult& r, const EpisodeRecord& rec) {
                    if (!options.progress) return;
                    std::lock_guard lock(mutex);
                    options.progress(r, rec, unit.variant->episodes);
                },
                message,
                write && options.save_q ? TrainedQSink([&](const rl::QFunction& q) {
                    save_q(saved_q_dir(folder.work, unit.id()), plan, *unit.variant, unit.seed, q);
                })
                                        : TrainedQSink());
            if (write && result.slopes) write_slope_diagnostics(folder.work, unit, *result.slopes);
            if (write) write_unit(folder.work, unit, result);
            result.slopes.reset();  // the records are written: free them
            std::lock_guard lock(mutex);
            ++done;
            if (write && scheduler.leader()) write_status(folder.work, kRunning, units);
            if (options.on_unit) options.on_unit(result, done, units.size());
            ran[i] = std::move(result);
        });
    } catch (const std::exception& e) {
        if (write && scheduler.leader()) write_status(folder.work, kFailed, units, e.what());
        throw;
    }
    scheduler.barrier();

    ExperimentResult out;
    if (!scheduler.leader()) {
        for (auto& r : ran)
            if (r) out.runs.push_back(std::move(*r));
        return out;
    }
    for (std::size_t i = 0; i < units.size(); ++i)
        out.runs.push_back(ran[i] ? std::move(*ran[i]) : read_finished_unit(folder.work, units[i], scheduler.processes()));
    out.summary = make_summary(plan, out.runs, seconds_since(t0), threads);
    if (write) {
        write_results(folder.work, out);
        if (plan.diagnostics.slopes) write_slope_correlation_summary(folder.work, units);
        write_status(folder.work, kComplete, units);
        publish_run_folder(folder);
    }
    return out;
}

}  // namespace ebnn::experiment
