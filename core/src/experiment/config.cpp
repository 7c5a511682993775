#include "ebnn/experiment/config.hpp"

#include <cctype>

#include "ebnn/arbitration.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/domain_theory_store.hpp"
#include "ebnn/json_schema.hpp"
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
    config.seeds = base["seeds"].get<std::vector<std::uint64_t>>();
    config.threads = base["threads"].get<int>();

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
        for (const auto& other : resolved_variants)
            if (other["name"] == variant.name)
                throw ConfigError(label + ": /variants/" + std::to_string(i) + "/name: variant name '" +
                                  variant.name + "' is used twice");

        const std::string at = label + ": ";
        auto& q = merged["q_function"];
        const auto q_plugin = q["plugin"].get<std::string>();
        require_plugin(registry, q_plugin, PluginKind::approximator, at + variant.origin["q_function"] + "/plugin");
        q["params"] = registry.resolve_params(q_plugin, q["params"], at + variant.origin["q_function"] + "/params");

        make_arbitration(arbitration_block(merged["arbitration"]), at + variant.origin["arbitration"]);

        // Test worlds: checked (params and dimensions) before anything is trained.
        auto& conditions = merged["evaluation"]["conditions"];
        const bool own_conditions = v.contains("evaluation") && v["evaluation"].contains("conditions");
        const std::string cond_origin =
            (own_conditions ? "/variants/" + std::to_string(i) + "/evaluation" : std::string("/evaluation")) +
            "/conditions/";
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
        variant.config = merged;
        if (variant.uses_domain_theory()) {
            const auto dt_origin = variant.origin["domain_theory"];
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
            }
        }
        variant.config = merged;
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
