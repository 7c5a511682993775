#include "ebnn/experiment/domain_theory_store.hpp"

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/domain_theory_training.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string model_file_name(int action) { return fmt::format("action-{}.ebnnmodel", action); }

std::uint64_t fnv1a(std::string_view bytes) {
    std::uint64_t h = 0xCBF29CE484222325ull;
    for (unsigned char c : bytes) h = (h ^ c) * 0x100000001B3ull;
    return h;
}

ApproximatorSpec action_model_spec(const DomainTheorySettings& s, Index obs_dim, int action) {
    ApproximatorSpec spec;
    spec.input_dim = obs_dim;
    spec.output_dim = obs_dim + 1;
    spec.params = s.params;
    spec.seed = derive_seed(s.seed, fmt::format("action_model/{}", action));
    return spec;
}

}  // namespace

DomainTheorySettings DomainTheorySettings::from_config(const json& config, std::uint64_t run_seed) {
    const json& dt = config.at("domain_theory");
    DomainTheorySettings s;
    s.env_plugin = config.at("environment").at("plugin").get<std::string>();
    s.env_params = config.at("environment").at("params");
    s.plugin = dt.at("plugin").get<std::string>();
    s.params = dt.at("params");
    s.examples_per_action = dt.at("examples_per_action").get<int>();
    s.test_examples_per_action = dt.at("test_examples_per_action").get<int>();
    s.walk_length = dt.at("walk_length").get<int>();
    s.payoff_scale = dt.at("payoff_scale").get<double>();
    s.seed = derive_seed(run_seed, "domain_theory");
    return s;
}

json DomainTheorySettings::to_json() const {
    return {{"environment", {{"plugin", env_plugin}, {"params", env_params}}},
            {"approximator", {{"plugin", plugin}, {"params", params}}},
            {"examples_per_action", examples_per_action},
            {"test_examples_per_action", test_examples_per_action},
            {"walk_length", walk_length},
            {"payoff_scale", payoff_scale},
            {"seed", seed}};
}

std::string DomainTheorySettings::key() const {
    return fmt::format("{}-{}-n{}-{:016x}", env_plugin, plugin, examples_per_action, fnv1a(to_json().dump()));
}

DomainTheory train_domain_theory(const DomainTheorySettings& s, PluginRegistry& registry, const fs::path& dir) {
    const auto env = registry.create_environment(s.env_plugin, s.env_params, "domain theory");
    const Index n = env->observation_dim();
    const int A = env->action_count();
    const auto train = rl::sample_transitions(*env, s.examples_per_action, s.walk_length, s.payoff_scale,
                                              derive_seed(s.seed, "train_transitions"));
    const auto test = rl::sample_transitions(*env, s.test_examples_per_action, s.walk_length, s.payoff_scale,
                                             derive_seed(s.seed, "test_transitions"));
    const auto models = rl::train_action_models(train, [&](int a) {
        return registry.create_approximator(s.plugin, action_model_spec(s, n, a), "domain theory");
    });
    std::vector<std::shared_ptr<const DifferentiableModel>> frozen(models.begin(), models.end());
    DomainTheory dt;
    dt.models = std::make_shared<rl::ActionModels>(frozen, n, s.payoff_scale);
    const auto test_error = rl::action_model_error(*dt.models, test);
    const auto train_error = rl::action_model_error(*dt.models, train);
    dt.test_rms = test_error.rms;
    dt.dir = dir;
    dt.trained_now = true;

    fs::create_directories(dir);
    json files = json::array();
    for (int a = 0; a < A; ++a) {
        save_model_file(dir / model_file_name(a), s.plugin, action_model_spec(s, n, a),
                        *models[static_cast<std::size_t>(a)]);
        files.push_back(model_file_name(a));
    }
    dt.manifest = {{"format", kDomainTheoryFormat},
                   {"key", s.key()},
                   {"environment", {{"plugin", s.env_plugin}, {"params", s.env_params}}},
                   {"observation_dim", n},
                   {"action_count", A},
                   {"approximator", {{"plugin", s.plugin}, {"params", s.params}}},
                   {"examples_per_action", s.examples_per_action},
                   {"test_examples_per_action", s.test_examples_per_action},
                   {"walk_length", s.walk_length},
                   {"payoff_scale", s.payoff_scale},
                   {"seed", s.seed},
                   {"test_rms", test_error.rms},
                   {"test_rms_per_action", test_error.rms_per_action},
                   {"train_rms", train_error.rms},
                   {"models", files}};
    // The manifest goes last: its presence means the folder is complete.
    write_file_atomically(dir / "manifest.json", dt.manifest.dump(2) + "\n");
    return dt;
}

json read_domain_theory_manifest(const fs::path& dir, const DomainTheoryExpectation& expected,
                                 const std::string& context) {
    const fs::path file = dir / "manifest.json";
    if (!fs::exists(file))
        throw ConfigError(context + ": no saved domain theory in " + dir.string() + " (manifest.json is missing)");
    const json m = load_json_file(file);
    const auto bad = [&](const std::string& what) {
        return ConfigError(context + ": " + file.string() + ": " + what);
    };
    if (!m.is_object() || m.value("format", 0) != kDomainTheoryFormat)
        throw bad(fmt::format("not a domain-theory manifest of format {}", kDomainTheoryFormat));
    for (const char* key : {"environment", "observation_dim", "action_count", "approximator", "payoff_scale", "models"})
        if (!m.contains(key)) throw bad(std::string("missing key \"") + key + "\"");
    const auto obs = m["observation_dim"].get<long long>();
    const auto actions = m["action_count"].get<int>();
    const auto env_plugin = m["environment"].value("plugin", std::string());
    if (expected.observation_dim > 0 && (obs != expected.observation_dim || actions != expected.action_count))
        throw DimensionError(fmt::format(
            "{}: the domain theory in {} has {} action models over observations of size {} (environment '{}'); "
            "the experiment's environment '{}' has {} actions and observations of size {}",
            context, dir.string(), actions, obs, env_plugin, expected.env_plugin, expected.action_count,
            expected.observation_dim));
    if (env_plugin != expected.env_plugin)
        throw bad(fmt::format("the domain theory was trained for environment '{}', the experiment uses '{}'",
                              env_plugin, expected.env_plugin));
    if (const json saved = m["environment"].value("params", json());
        !expected.env_params.is_null() && saved != expected.env_params) {
        std::string differences;
        for (const auto& op : json::diff(saved, expected.env_params)) {
            const json::json_pointer where(op["path"].get<std::string>());
            differences += fmt::format("\n    {}: trained with {}, the experiment has {}", where.to_string(),
                                       saved.contains(where) ? saved[where].dump() : "(absent)",
                                       expected.env_params.contains(where) ? expected.env_params[where].dump()
                                                                           : "(absent)");
        }
        throw bad("the domain theory was trained for other environment parameters:" + differences);
    }
    if (!m["models"].is_array() || static_cast<int>(m["models"].size()) != actions)
        throw bad("\"models\" must list one model file per action");
    return m;
}

DomainTheory load_domain_theory(const fs::path& dir, PluginRegistry& registry,
                                const DomainTheoryExpectation& expected, const std::string& context) {
    DomainTheory dt;
    dt.manifest = read_domain_theory_manifest(dir, expected, context);
    const auto n = static_cast<Index>(dt.manifest["observation_dim"].get<long long>());
    std::vector<std::shared_ptr<const DifferentiableModel>> models;
    for (const auto& name : dt.manifest["models"]) {
        auto loaded = load_model_file(dir / name.get<std::string>(), registry);
        if (loaded.model->input_dim() != n || loaded.model->output_dim() != n + 1)
            throw DimensionError(fmt::format("{}: {} maps {} -> {}, the manifest says {} -> {}", context,
                                             (dir / name.get<std::string>()).string(), loaded.model->input_dim(),
                                             loaded.model->output_dim(), n, n + 1));
        models.push_back(std::move(loaded.model));
    }
    dt.models = std::make_shared<rl::ActionModels>(models, n, dt.manifest["payoff_scale"].get<double>());
    dt.test_rms = dt.manifest.value("test_rms", -1.0);
    dt.dir = dir;
    return dt;
}

DomainTheoryCache::DomainTheoryCache(fs::path root, PluginRegistry& registry)
    : root_(std::move(root)), registry_(registry) {}

DomainTheory DomainTheoryCache::get(const DomainTheorySettings& settings) {
    const std::string key = settings.key();
    std::shared_ptr<Entry> entry;
    {
        std::lock_guard lock(mutex_);
        auto& slot = entries_[key];
        if (!slot) slot = std::make_shared<Entry>();
        entry = slot;
    }
    std::lock_guard lock(entry->mutex);
    if (entry->value) {
        DomainTheory copy = *entry->value;
        copy.trained_now = false;
        return copy;
    }
    const fs::path dir = root_ / key;
    DomainTheory dt;
    if (fs::exists(dir / "manifest.json")) {
        const DomainTheoryExpectation expected{settings.env_plugin, settings.env_params, 0, 0};
        dt = load_domain_theory(dir, registry_, expected, "domain-theory cache");
        if (dt.manifest.value("key", std::string()) != key)
            throw ConfigError("domain-theory cache: " + dir.string() + " holds another domain theory (key " +
                              dt.manifest.value("key", std::string("?")) + ")");
    } else {
        dt = train_domain_theory(settings, registry_, dir);
    }
    entry->value = std::make_shared<DomainTheory>(dt);
    return dt;
}

}  // namespace ebnn::experiment
