#include "ebnn/experiment/config.hpp"

#include <cctype>
#include <charconv>

#include <fmt/format.h>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Blocks a variant may override, in the order they are checked.
constexpr const char* kVariantBlocks[] = {"domain_theory", "q_function", "arbitration", "learner", "evaluation"};

void require_plugin(PluginRegistry& registry, const std::string& name, PluginKind kind, const std::string& context) {
    const PluginInfo* info = nullptr;
    try {
        info = &registry.info(name);
    } catch (const PluginError& e) {
        throw PluginError(context + ": " + e.what());
    }
    if (info->kind != kind)
        throw PluginError(context + ": plugin '" + name + "' is an " + to_string(info->kind) + ", but an " +
                          to_string(kind) + " is needed here");
}

json arbitration_block(const json& a) {
    json out = {{"policy", a.at("policy")}};
    if (a["policy"] == "lob*") out["delta_max"] = a.at("delta_max");
    if (a["policy"] == "static") out["alpha"] = a.at("alpha");
    return out;
}

}  // namespace

bool Variant::uses_domain_theory() const { return config.at("arbitration").at("policy") != "induction"; }

std::string Variant::origin_of(const std::string& block, const std::string& key) const {
    const bool own = overrides.contains(block) && overrides[block].is_object() && overrides[block].contains(key);
    return (own ? origin.at(block) : "/" + block) + "/" + key;
}

RunSettings run_settings(const Variant& variant, const std::string& label) {
    const json& l = variant.config.at("learner");
    const auto at = [&](const std::string& key) { return label + ": " + variant.origin_of("learner", key); };
    RunSettings r;
    rl::LearnerSettings& s = r.learner;
    s.td.gamma = l.at("gamma").get<double>();
    s.td.lambda = l.at("lambda").get<double>();
    s.slope_clip = l.at("slope_clip").get<double>();
    s.max_steps = checked_count<int>(l.at("max_steps"), at("max_steps"));
    s.delta_mode = l.at("delta") == "chain" ? rl::DeltaMode::chain : rl::DeltaMode::step;
    s.success_reward = l.at("success_reward").get<double>();
    s.q_min = l.at("q_bounds").at(0).get<double>();
    s.q_max = l.at("q_bounds").at(1).get<double>();
    if (!(s.q_min < s.q_max))
        throw ConfigError(at("q_bounds") + ": expected [lo, hi] with lo < hi, got " + l["q_bounds"].dump());
    s.exploration = rl::ExplorationSettings::from_json(l.at("exploration"));
    r.episodes = checked_count<int>(l.at("episodes"), at("episodes"));
    r.test_starts = checked_count<int>(variant.config.at("evaluation").at("test_starts"),
                                       label + ": " + variant.origin_of("evaluation", "test_starts"));
    return r;
}

ApproximatorSpec q_function_spec(const Variant& variant, Index observation_dim, int action, std::uint64_t run_seed) {
    ApproximatorSpec spec;
    spec.input_dim = observation_dim;
    spec.output_dim = 1;
    spec.params = variant.config.at("q_function").at("params");
    spec.seed = derive_seed(derive_seed(run_seed, "init"), fmt::format("q/{}", action));
    return spec;
}

std::string seed_text_error(const std::string& text) {
    std::uint64_t value = 0;
    const char* end = text.data() + text.size();
    // from_chars takes decimal digits only: no sign, no "0x", no spaces, and
    // it reports overflow instead of wrapping (strtoull turns "-1" into 2^64 - 1).
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    if (text.empty() || error != std::errc() || stop != end || value > kMaxSeed)
        return "'" + text + "' is not a seed: expected a whole number from 0 to " + std::to_string(kMaxSeed);
    return {};
}

const json& experiment_schema() {
    static const json schema = [] {
        const fs::path file = schema_dir() / "experiment.schema.json";
        json s = load_json_file(file);
        check_schema(s, file.string());
        return s;
    }();
    return schema;
}

std::string slug(const std::string& name) {
    std::string out;
    for (unsigned char c : name) {
        if (std::isalnum(c)) out += static_cast<char>(std::tolower(c));
        else if (!out.empty() && out.back() != '-') out += '-';
    }
    while (!out.empty() && out.back() == '-') out.pop_back();
    return out.empty() ? "variant" : out;
}

ExperimentConfig load_experiment(const fs::path& file, PluginRegistry& registry) {
    const json document = load_json_file(file);
    auto config = parse_experiment(document, file.string(), file.parent_path(), registry);
    config.file = file;
    if (config.name.empty()) config.name = file.stem().string();
    config.resolved["name"] = config.name;
    return config;
}

ExperimentConfig parse_experiment(const json& document, const std::string& label, const fs::path& base_dir,
                                  PluginRegistry& registry) {
    const json& schema = experiment_schema();
    validate_json(document, schema, label);

    json base = document;
    base.erase("variants");
    base = with_defaults(base, schema);

    ExperimentConfig config;
    config.label = label;
    config.name = base["name"].get<std::string>();
    for (std::size_t i = 0; i < base["seeds"].size(); ++i)
        config.seeds.push_back(static_cast<std::uint64_t>(
            checked_count<std::int64_t>(base["seeds"][i], label + ": /seeds/" + std::to_string(i))));
    config.threads = checked_count<int>(base["threads"], label + ": /threads");

    // The environment is shared by every variant: check it once and probe its dimensions.
    auto& env_block = base["environment"];
    const auto env_plugin = env_block["plugin"].get<std::string>();
    require_plugin(registry, env_plugin, PluginKind::environment, label + ": /environment/plugin");
    env_block["params"] = registry.resolve_params(env_plugin, env_block["params"], label + ": /environment/params");
    {
        const auto env = registry.create_environment(env_plugin, env_block["params"], label + ": /environment/params");
        config.observation_dim = env->observation_dim();
        config.action_count = env->action_count();
    }
    const DomainTheoryExpectation expected{env_plugin, env_block["params"], config.observation_dim,
                                           config.action_count};

    json overrides = document.value("variants", json::array());
    if (overrides.empty()) overrides.push_back({{"name", config.name.empty() ? "main" : config.name}});
    json resolved_variants = json::array();
    for (std::size_t i = 0; i < overrides.size(); ++i) {
        const json& v = overrides[i];
        Variant variant;
        variant.name = v.at("name").get<std::string>();
        if (document.contains("variants")) variant.overrides = v;
        for (const auto& [key, value] : base.items()) variant.origin[key] = "/" + key;
        json merged = base;
        for (const char* key : kVariantBlocks) {
            if (!v.contains(key)) continue;
            variant.origin[key] = "/variants/" + std::to_string(i) + "/" + key;
            const json& patch = v[key];
            // Another plugin's params have nothing to inherit from the base block.
            if (patch.contains("plugin") && patch["plugin"] != merged[key].value("plugin", json()))
                merged[key] = patch;
            else
                merged[key].merge_patch(patch);
        }
        merged = with_defaults(merged, schema);
        const std::string vlabel = label + " (variant '" + variant.name + "')";
        validate_json(merged, schema, vlabel);
        for (std::size_t j = 0; j < config.variants.size(); ++j) {
            const std::string& other = config.variants[j].name;
            const std::string where = label + ": /variants/" + std::to_string(i) + "/name: ";
            if (other == variant.name) throw ConfigError(where + "variant name '" + variant.name + "' is used twice");
            // Results go to runs/<slug>-seed<seed>.csv: two names with one
            // slug would silently overwrite each other's files.
            if (slug(other) == slug(variant.name))
                throw ConfigError(where + "variant '" + variant.name + "' and variant '" + other + "' (/variants/" +
                                  std::to_string(j) + "/name) would both write runs/" + slug(variant.name) +
                                  "-seed<seed>.csv (file names keep only letters and digits, in lower case); "
                                  "rename one of them");
        }

        const std::string at = label + ": ";
        auto& q = merged["q_function"];
        const auto q_plugin = q["plugin"].get<std::string>();
        require_plugin(registry, q_plugin, PluginKind::approximator, at + variant.origin["q_function"] + "/plugin");
        q["params"] = registry.resolve_params(q_plugin, q["params"], at + variant.origin["q_function"] + "/params");

        make_arbitration(arbitration_block(merged["arbitration"]), at + variant.origin["arbitration"]);
        variant.config = merged;
        run_settings(variant, label);  // for its checks; every run reads them again

        // Test worlds: checked (params and dimensions) before anything is trained.
        auto& conditions = merged["evaluation"]["conditions"];
        const std::string cond_origin = variant.origin_of("evaluation", "conditions") + "/";
        for (std::size_t k = 0; k < conditions.size(); ++k) {
            const std::string cat = at + cond_origin + std::to_string(k);
            const auto cname = conditions[k]["name"].get<std::string>();
            if (cname == "training")
                throw ConfigError(cat + "/name: 'training' names the training world, which is always reported");
            for (std::size_t j = 0; j < k; ++j)
                if (conditions[j]["name"] == cname)
                    throw ConfigError(cat + "/name: condition name '" + cname + "' is used twice");
            auto& params = conditions[k]["params"];
            params = registry.resolve_params(env_plugin, params, cat + "/params");
            const auto env = registry.create_environment(env_plugin, params, cat + "/params");
            if (env->observation_dim() != config.observation_dim || env->action_count() != config.action_count)
                throw DimensionError(cat + "/params: the test world has " + std::to_string(env->observation_dim()) +
                                     " observations and " + std::to_string(env->action_count()) +
                                     " actions, but the training world " + std::to_string(config.observation_dim) +
                                     " and " + std::to_string(config.action_count) +
                                     "; the learned Q cannot be tested there");
        }

        auto& dt = merged["domain_theory"];
        const auto dt_origin = variant.origin["domain_theory"];
        if (variant.uses_domain_theory()) {
            if (const auto path = dt["path"].get<std::string>(); !path.empty()) {
                const fs::path dir = fs::absolute(fs::path(path).is_absolute() ? fs::path(path) : base_dir / path)
                                         .lexically_normal();
                const json manifest = read_domain_theory_manifest(dir, expected, at + dt_origin + "/path");
                dt["path"] = dir.string();
                const auto saved_plugin = manifest.at("approximator").at("plugin").get<std::string>();
                require_plugin(registry, saved_plugin, PluginKind::approximator, at + dt_origin + "/path");
            } else {
                const auto dt_plugin = dt["plugin"].get<std::string>();
                require_plugin(registry, dt_plugin, PluginKind::approximator, at + dt_origin + "/plugin");
                dt["params"] = registry.resolve_params(dt_plugin, dt["params"], at + dt_origin + "/params");
                for (const char* count : {"examples_per_action", "test_examples_per_action", "walk_length"})
                    checked_count<int>(dt[count], at + variant.origin_of("domain_theory", count));
            }
        }
        variant.config = merged;

        // Every plugin object a run of this variant builds is built here once,
        // with the run's specs (for the first seed), so that what only a
        // plugin's factory refuses (a parameter combination, a size that does
        // not fit the world) is refused now, naming its block, not mid-run.
        const std::uint64_t first_seed = config.seeds.front();
        for (int a = 0; a < config.action_count; ++a)
            registry.create_approximator(q_plugin, q_function_spec(variant, config.observation_dim, a, first_seed),
                                         at + variant.origin["q_function"] + "/params");
        if (variant.uses_domain_theory()) {
            if (const auto dir = dt["path"].get<std::string>(); !dir.empty()) {
                load_domain_theory(dir, registry, expected, at + dt_origin + "/path");
            } else {
                // As DomainTheorySettings and train_domain_theory make them.
                const auto s = DomainTheorySettings::from_config(variant.config, first_seed);
                for (int a = 0; a < config.action_count; ++a) {
                    ApproximatorSpec spec;
                    spec.input_dim = config.observation_dim;
                    spec.output_dim = config.observation_dim + 1;
                    spec.params = s.params;
                    spec.seed = derive_seed(s.seed, fmt::format("action_model/{}", a));
                    registry.create_approximator(s.plugin, spec, at + dt_origin + "/params");
                }
            }
        }
        json shown = merged;
        shown.erase("name");
        shown.erase("seeds");
        shown.erase("threads");
        shown.erase("$schema");
        shown.erase("description");
        shown = json{{"name", variant.name}, {"config", shown}};
        resolved_variants.push_back(shown);
        config.variants.push_back(std::move(variant));
    }
    config.resolved = base;
    config.resolved["variants"] = resolved_variants;
    return config;
}

}  // namespace ebnn::experiment
