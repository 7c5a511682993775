#include "ebnn/experiment/saved_run.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/experiment/runner.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const json& conditions_schema() {
    static const json schema = load_shipped_schema("conditions.schema.json");
    return schema;
}

template <class T, class Name>
std::string listing(const std::vector<T>& items, Name name) {
    std::string out;
    for (const auto& item : items) out += (out.empty() ? "" : ", ") + name(item);
    return out;
}

}  // namespace

SavedRun open_saved_run(const fs::path& dir, PluginRegistry& registry) {
    const fs::path config = dir / "config.resolved.json";
    if (!fs::is_directory(dir)) throw Error(dir.string() + ": not a run folder (not a folder)");
    if (!fs::is_regular_file(config))
        throw Error(dir.string() + ": not a run folder (no config.resolved.json; `ebnn run` writes one)");
    SavedRun run;
    run.dir = dir;
    run.plan = load_experiment(config, registry);
    run.units = units_of(run.plan, run.plan.seeds);
    return run;
}

std::vector<const Unit*> select_units(const SavedRun& run, const std::string& variant,
                                      std::optional<std::uint64_t> seed) {
    const auto& variants = run.plan.variants;
    if (!variant.empty() && std::none_of(variants.begin(), variants.end(),
                                         [&](const VariantPlan& v) { return v.name == variant; }))
        throw Error(fmt::format("{}: no variant '{}' in this run (variants: {})", run.dir.string(), variant,
                                listing(variants, [](const VariantPlan& v) { return "'" + v.name + "'"; })));
    const auto& seeds = run.plan.seeds;
    if (seed && std::find(seeds.begin(), seeds.end(), *seed) == seeds.end())
        throw Error(fmt::format("{}: no seed {} in this run (seeds: {})", run.dir.string(), *seed,
                                listing(seeds, [](std::uint64_t s) { return std::to_string(s); })));
    std::vector<const Unit*> out;
    for (const auto& u : run.units)
        if ((variant.empty() || u.variant->name == variant) && (!seed || u.seed == *seed)) out.push_back(&u);
    return out;
}

SavedQ load_unit_q(const SavedRun& run, const Unit& unit, PluginRegistry& registry) {
    const fs::path dir = saved_q_dir(run.dir, unit.id());
    if (!has_saved_q(dir))
        throw ModelFileError(fmt::format("{}: unit {} has no saved Q (no {}); run it with `ebnn run --save-q`",
                                         run.dir.string(), unit.id(), fs::relative(dir, run.dir).string()));
    SavedQ q = load_saved_q(dir, registry, run.plan.observation_dim, run.plan.action_count);
    if (q.variant != unit.variant->name || q.seed != unit.seed)
        throw ModelFileError(fmt::format("{}: the saved Q of variant '{}' seed {}, not of unit {}", dir.string(),
                                         q.variant, q.seed, unit.id()));
    return q;
}

std::vector<TestWorld> worlds_of(const ExperimentPlan& plan, const VariantPlan& variant) {
    std::vector<TestWorld> worlds{{"training", plan.environment}};
    for (const auto& c : variant.evaluation.conditions) worlds.push_back({c.name, c.world});
    return worlds;
}

std::vector<TestWorld> read_conditions_file(const fs::path& file, const ExperimentPlan& plan,
                                            PluginRegistry& registry) {
    const json doc = load_json_file(file);
    validate_json(doc, conditions_schema(), file.string());
    std::vector<TestWorld> worlds;
    const json& conditions = doc["conditions"];
    for (std::size_t k = 0; k < conditions.size(); ++k) {
        const std::string at = fmt::format("{}: /conditions/{}", file.string(), k);
        TestWorld world{conditions[k]["name"].get<std::string>(), {}};
        if (world.name == "training")
            throw ConfigError(at + "/name: 'training' names the run's own environment, which is always there");
        for (const auto& w : worlds)
            if (w.name == world.name)
                throw ConfigError(at + "/name: condition name '" + world.name + "' is used twice");
        world.environment.plugin = plan.environment.plugin;
        world.environment.params_at = at + "/params";
        world.environment.params =
            registry.resolve_params(plan.environment.plugin, conditions[k]["params"], world.environment.params_at);
        const auto env = registry.create_environment(world.environment.plugin, world.environment.params,
                                                     world.environment.params_at);
        if (env->observation_dim() != plan.observation_dim || env->action_count() != plan.action_count)
            throw DimensionError(fmt::format("{}: this world has {} observations and {} actions, the run's {} and {}",
                                             world.environment.params_at, env->observation_dim(), env->action_count(),
                                             plan.observation_dim, plan.action_count));
        worlds.push_back(std::move(world));
    }
    return worlds;
}

const TestWorld& find_world(const std::vector<TestWorld>& worlds, const std::string& name) {
    for (const auto& w : worlds)
        if (w.name == name) return w;
    throw Error(fmt::format("no condition '{}' (conditions: {})", name,
                            listing(worlds, [](const TestWorld& w) { return "'" + w.name + "'"; })));
}

std::optional<rl::Evaluation> recorded_result(const SavedRun& run, const Unit& unit, const std::string& world) {
    const auto result = read_unit(run.dir, unit);
    if (!result || result->episodes.empty()) return std::nullopt;
    if (world == "training") return rl::Evaluation{result->episodes.back().test_success, result->episodes.back().test_mean_steps};
    for (const auto& c : result->conditions)
        if (c.name == world) return rl::Evaluation{c.test_success, c.test_mean_steps};
    return std::nullopt;
}

rl::Evaluation evaluate_saved_q(const rl::QFunction& q, const VariantPlan& variant, std::uint64_t seed,
                                const TestWorld& world, int starts, PluginRegistry& registry) {
    const auto env =
        registry.create_environment(world.environment.plugin, world.environment.params, world.environment.params_at);
    const int count = starts > 0 ? starts : variant.evaluation.test_starts;
    return rl::evaluate_greedy(*env, q, test_starts(count, seed), variant.learner.max_steps,
                               variant.learner.success_reward);
}

}  // namespace ebnn::experiment
