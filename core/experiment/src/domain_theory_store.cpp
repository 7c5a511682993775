#include "ebnn/experiment/domain_theory_store.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/files.hpp"
#include "ebnn/hash.hpp"
#include "ebnn/json_schema.hpp"
#include "ebnn/model_file.hpp"
#include "ebnn/random.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/rl/domain_theory_training.hpp"
#include "ebnn/version.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string model_file_name(int action) { return fmt::format("action-{}.ebnnmodel", action); }

constexpr const char* kLockName = ".ebnn-write.lock";

/// An exclusive lock on a domain-theory folder for as long as it lives (see
/// the header). flock, not a lock file's existence: the kernel releases it
/// when its holder dies, so a killed writer never blocks the next one.
class FolderLock {
public:
    explicit FolderLock(const fs::path& dir) {
        const auto fail = [&](const std::string& what) {
            throw Error("cannot write the domain theory " + dir.string() + ": " + what);
        };
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) fail(ec.message());
        const fs::path file = dir / kLockName;
        fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd_ < 0) fail(file.string() + ": " + std::strerror(errno));
        while (::flock(fd_, LOCK_EX) != 0) {
            if (errno == EINTR) continue;
            const int error = errno;
            ::close(fd_);
            // Some network file systems (Lustre without -o flock, NFS
            // without a lock service) have no locks: say where the cache must go.
            const bool unsupported = error == ENOLCK || error == ENOSYS || error == EOPNOTSUPP;
            fail(file.string() + ": cannot lock: " + std::strerror(error) +
                 (unsupported ? " (the domain-theory cache needs a file system with file locks, "
                                "see docs/cluster.md)"
                              : ""));
        }
    }
    ~FolderLock() { ::close(fd_); }
    FolderLock(const FolderLock&) = delete;
    FolderLock& operator=(const FolderLock&) = delete;

private:
    int fd_ = -1;
};

/// A temporary file of write_file_atomically: ".<name>.tmp<digits>".
bool is_temporary_file_name(const std::string& name) {
    const auto at = name.rfind(".tmp");
    if (name.size() < 2 || name[0] != '.' || at == std::string::npos || at == 0 || at + 4 == name.size())
        return false;
    return name.find_first_not_of("0123456789", at + 4) == std::string::npos;
}

/// Deletes the temporary files of killed writes in `dir`; call with the
/// folder's lock held, so that none of them belongs to a live writer.
void remove_leftovers(const fs::path& dir) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        std::error_code ignored;  // a leftover that cannot be removed stays harmless: it is never read
        if (entry.is_regular_file(ignored) && is_temporary_file_name(entry.path().filename().string()))
            fs::remove(entry.path(), ignored);
    }
}

/// A manifest's name for a model file: one plain name inside the folder.
bool is_plain_file_name(const std::string& name) {
    return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
           name.find('\0') == std::string::npos;
}

}  // namespace

ApproximatorSpec action_model_spec(const DomainTheorySettings& s, Index obs_dim, int action) {
    ApproximatorSpec spec;
    spec.input_dim = obs_dim;
    spec.output_dim = obs_dim + 1;
    spec.params = s.params;
    spec.seed = derive_seed(s.seed, fmt::format("action_model/{}", action));
    return spec;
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

json DomainTheorySettings::code_versions(PluginRegistry& registry) const {
    json plugins = json::object();
    for (const auto& name : {env_plugin, plugin}) {
        const auto& info = registry.info(name);
        plugins[info.name] = info.version;
    }
    return {{"ebnn", kVersion}, {"plugin_api", kPluginApiVersion}, {"plugins", plugins}};
}

std::string DomainTheorySettings::key(const json& code_versions) const {
    const json identity = {{"settings", to_json()}, {"versions", code_versions}};
    // Only [A-Za-z0-9_-] in the folder name, whatever the plugins are called.
    std::string name = fmt::format("{}-{}-n{}", env_plugin, plugin, examples_per_action);
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    return fmt::format("{}-{:016x}", name, fnv1a(identity.dump()));
}

std::string param_differences(const json& saved, const json& wanted) {
    std::string differences;
    for (const auto& op : json::diff(saved, wanted)) {
        const json::json_pointer at(op["path"].get<std::string>());
        differences += fmt::format("\n    {}: trained with {}, the experiment has {}", at.to_string(),
                                   saved.contains(at) ? saved[at].dump() : "(absent)",
                                   wanted.contains(at) ? wanted[at].dump() : "(absent)");
    }
    return differences;
}

namespace {

/// Action models trained and measured, before they are saved.
struct TrainedModels {
    Index observation_dim = 0;
    int action_count = 0;
    std::vector<std::shared_ptr<Approximator>> approximators;
    std::shared_ptr<const rl::ActionModels> models;
    rl::ModelError test_error, train_error;
};

TrainedModels train_models(const DomainTheorySettings& s, PluginRegistry& registry) {
    const auto env = registry.create_environment(s.env_plugin, s.env_params, "domain theory");
    const Index n = env->observation_dim();
    const auto train = rl::sample_transitions(*env, s.examples_per_action, s.walk_length, s.payoff_scale,
                                              derive_seed(s.seed, "train_transitions"));
    const auto test = rl::sample_transitions(*env, s.test_examples_per_action, s.walk_length, s.payoff_scale,
                                             derive_seed(s.seed, "test_transitions"));
    TrainedModels t;
    t.observation_dim = n;
    t.action_count = env->action_count();
    t.approximators = rl::train_action_models(train, [&](int a) {
        return registry.create_approximator(s.plugin, action_model_spec(s, n, a), "domain theory");
    });
    std::vector<std::shared_ptr<const DifferentiableModel>> frozen(t.approximators.begin(), t.approximators.end());
    t.models = std::make_shared<rl::ActionModels>(frozen, n, s.payoff_scale);
    t.test_error = rl::action_model_error(*t.models, test);
    t.train_error = rl::action_model_error(*t.models, train);
    return t;
}

json manifest_of(const DomainTheorySettings& s, const json& versions, const std::string& plugin_name,
                 const TrainedModels& t, const json& files) {
    return {{"format", kDomainTheoryFormat},
            {"key", s.key(versions)},
            {"versions", versions},
            {"environment", {{"plugin", s.env_plugin}, {"params", s.env_params}}},
            {"observation_dim", t.observation_dim},
            {"action_count", t.action_count},
            {"approximator", {{"plugin", plugin_name}, {"params", s.params}}},
            {"examples_per_action", s.examples_per_action},
            {"test_examples_per_action", s.test_examples_per_action},
            {"walk_length", s.walk_length},
            {"payoff_scale", s.payoff_scale},
            {"seed", s.seed},
            {"test_rms", t.test_error.rms},
            {"test_rms_per_action", t.test_error.rms_per_action},
            {"train_rms", t.train_error.rms},
            {"models", files}};
}

/// The model files, then the manifest (see the header); returns the manifest.
json save_models(const DomainTheorySettings& s, const json& versions, const TrainedModels& t,
                 PluginRegistry& registry, const fs::path& dir) {
    // From here on the folder is incomplete: no manifest until the end.
    std::error_code ec;
    fs::remove(dir / "manifest.json", ec);
    if (ec) throw Error("cannot rewrite the domain theory " + dir.string() + ": manifest.json: " + ec.message());
    remove_leftovers(dir);
    // Files name the plugin by its registered name, never by a path the
    // config may have used: readers look it up on the search path.
    const std::string plugin_name = registry.info(s.plugin).name;
    json files = json::array();
    for (int a = 0; a < t.action_count; ++a) {
        save_model_file(dir / model_file_name(a), plugin_name, action_model_spec(s, t.observation_dim, a),
                        *t.approximators[static_cast<std::size_t>(a)]);
        files.push_back(model_file_name(a));
    }
    const json manifest = manifest_of(s, versions, plugin_name, t, files);
    // The manifest goes last: its presence means the folder is complete.
    write_file_atomically(dir / "manifest.json", manifest.dump(2) + "\n");
    return manifest;
}

StoredActionModels train_into(const DomainTheorySettings& s, const json& versions, PluginRegistry& registry,
                              const fs::path& dir) {
    const TrainedModels t = train_models(s, registry);
    StoredActionModels stored;
    stored.models = t.models;
    stored.test_rms = t.test_error.rms;
    stored.dir = dir;
    stored.trained_now = true;
    stored.manifest = save_models(s, versions, t, registry, dir);
    return stored;
}

}  // namespace

StoredActionModels train_domain_theory(const DomainTheorySettings& s, PluginRegistry& registry, const fs::path& dir) {
    const json versions = s.code_versions(registry);
    const FolderLock lock(dir);
    return train_into(s, versions, registry, dir);
}

namespace {

/// Every field of a manifest that is read anywhere, type- and range-checked,
/// so that a malformed manifest is a ModelFileError naming the file and the
/// key, never a json exception.
void check_manifest_fields(const json& m, const std::string& where) {
    const auto bad = [&](const std::string& pointer, const std::string& expected) {
        const json::json_pointer at(pointer);
        return ModelFileError(fmt::format("{}: {}: must be {}, got {}", where, pointer, expected,
                                          m.contains(at) ? m[at].dump() : "nothing"));
    };
    const auto require = [&](const std::string& pointer, bool (json::*is)() const noexcept, const char* expected,
                             bool optional = false) {
        const json::json_pointer at(pointer);
        if (optional && !m.contains(at)) return;
        if (!m.contains(at)) throw ModelFileError(where + ": " + pointer + ": missing");
        if (!(m[at].*is)()) throw bad(pointer, expected);
    };
    const auto count = [&](const char* key, long long max) {
        const std::string pointer = std::string("/") + key;
        require(pointer, &json::is_number_integer, "an integer");
        if (const auto v = m[key].get<long long>(); v < 1 || v > max)
            throw bad(pointer, fmt::format("an integer from 1 to {}", max));
    };
    require("/environment", &json::is_object, "an object");
    require("/environment/plugin", &json::is_string, "a string");
    count("observation_dim", kMaxModelDim);
    count("action_count", INT_MAX);
    require("/approximator", &json::is_object, "an object");
    require("/approximator/plugin", &json::is_string, "a string");
    if (!is_bare_plugin_name(m["approximator"]["plugin"].get<std::string>()))
        throw bad("/approximator/plugin", "a plugin name ([a-z0-9][a-z0-9_-]*, found on the plugin search path)");
    require("/approximator/params", &json::is_object, "an object", true);
    require("/payoff_scale", &json::is_number, "a number");
    if (const double scale = m["payoff_scale"].get<double>(); !(std::isfinite(scale) && scale > 0))
        throw bad("/payoff_scale", "a positive number");
    require("/test_rms", &json::is_number, "a number", true);
    require("/key", &json::is_string, "a string", true);
    require("/versions", &json::is_object, "an object", true);
    require("/models", &json::is_array, "an array");
    if (m["models"].size() != m["action_count"].get<std::size_t>())
        throw bad("/models", fmt::format("a list of one model file per action ({})", m["action_count"].get<int>()));
    for (std::size_t a = 0; a < m["models"].size(); ++a) {
        const auto pointer = fmt::format("/models/{}", a);
        require(pointer, &json::is_string, "a file name");
        if (!is_plain_file_name(m["models"][a].get<std::string>()))
            throw bad(pointer, "the name of a file in the folder (no \"/\", no \"..\")");
    }
}

/// `dir`/`name`, refused if it resolves (through a symbolic link) outside `dir`.
fs::path model_path(const fs::path& dir, const std::string& name, const std::string& context) {
    const fs::path file = dir / name;
    std::error_code ec;
    const fs::path real_dir = fs::canonical(dir, ec);
    if (const fs::path real = fs::canonical(file, ec); !ec && real.parent_path() != real_dir)
        throw ModelFileError(fmt::format("{}: {} resolves to {}, outside the domain theory's folder", context,
                                         file.string(), real.string()));
    return file;
}

/// The manifest's sizes and environment are the experiment's.
void check_manifest_fits(const json& m, const fs::path& dir, const DomainTheoryExpectation& expected,
                         const std::string& context) {
    const std::string where = context + ": " + (dir / "manifest.json").string();
    const auto obs = m["observation_dim"].get<long long>();
    const auto actions = m["action_count"].get<int>();
    const auto env_plugin = m["environment"]["plugin"].get<std::string>();
    if (expected.observation_dim > 0 && (obs != expected.observation_dim || actions != expected.action_count))
        throw DimensionError(fmt::format(
            "{}: the domain theory in {} has {} action models over observations of size {} (environment '{}'); "
            "the experiment's environment '{}' has {} actions and observations of size {}",
            context, dir.string(), actions, obs, env_plugin, expected.env_plugin, expected.action_count,
            expected.observation_dim));
    if (env_plugin != expected.env_plugin)
        throw ConfigError(fmt::format("{}: the domain theory was trained for environment '{}', the experiment uses '{}'",
                                      where, env_plugin, expected.env_plugin));
    if (const json saved = m["environment"].value("params", json());
        !expected.env_params.is_null() && saved != expected.env_params)
        throw ConfigError(where + ": the domain theory was trained for other environment parameters:" +
                          param_differences(saved, expected.env_params) +
                          "\n  (action models of another world are used only by request: \"transfer\": true "
                          "in the domain_theory block)");
}

/// The model files' containers and headers too (not their payloads), so
/// that a config naming this folder is refused at once, before a run
/// writes anything.
void check_model_headers(const json& m, const fs::path& dir, const std::string& context) {
    const auto n = static_cast<Index>(m["observation_dim"].get<long long>());
    const auto plugin = m["approximator"]["plugin"].get<std::string>();
    for (const auto& name : m["models"]) {
        const fs::path model = model_path(dir, name.get<std::string>(), context);
        LoadedModel header;
        try {
            header = check_model_file(model, {n, n + 1, ""});
        } catch (const ModelFileError& e) {
            throw ModelFileError(context + ": " + e.what());
        }
        if (header.plugin_name != plugin)
            throw ModelFileError(fmt::format("{}: {}: header: \"plugin\" is '{}', the manifest says '{}'", context,
                                             model.string(), header.plugin_name, plugin));
    }
}

}  // namespace

json read_domain_theory_manifest(const fs::path& dir, const DomainTheoryExpectation& expected,
                                 const std::string& context) {
    const fs::path file = dir / "manifest.json";
    if (!fs::exists(file))
        throw ConfigError(context + ": no saved domain theory in " + dir.string() + " (manifest.json is missing)");
    const json m = load_json_file(file);
    const std::string where = context + ": " + file.string();
    if (!m.is_object() || !m.contains("format") || m["format"] != kDomainTheoryFormat)
        throw ModelFileError(fmt::format("{}: not a domain-theory manifest of format {}", where, kDomainTheoryFormat));
    check_manifest_fields(m, where);
    check_manifest_fits(m, dir, expected, context);
    check_model_headers(m, dir, context);
    return m;
}

namespace {

/// load_domain_theory, building the models with `plugin` (the cache: the
/// config's own reference, which may be a path) or, if empty, with the
/// manifest's bare name on the search path.
StoredActionModels load_checked(const fs::path& dir, PluginRegistry& registry, const DomainTheoryExpectation& expected,
                          const std::string& context, const std::string& plugin) {
    StoredActionModels dt;
    dt.manifest = read_domain_theory_manifest(dir, expected, context);
    const auto n = static_cast<Index>(dt.manifest["observation_dim"].get<long long>());
    std::vector<std::shared_ptr<const DifferentiableModel>> models;
    for (const auto& name : dt.manifest["models"]) {
        const fs::path file = model_path(dir, name.get<std::string>(), context);
        const ModelFileExpectation shape{n, n + 1, plugin};
        LoadedModel loaded;
        try {
            loaded = load_model_file(file, registry, shape);
        } catch (const ModelFileError& e) {
            throw ModelFileError(context + ": " + e.what());
        }
        if (loaded.model->input_dim() != n || loaded.model->output_dim() != n + 1)
            throw DimensionError(fmt::format("{}: {} maps {} -> {}, the manifest says {} -> {}", context,
                                             file.string(), loaded.model->input_dim(), loaded.model->output_dim(),
                                             n, n + 1));
        models.push_back(std::move(loaded.model));
    }
    dt.models = std::make_shared<rl::ActionModels>(models, n, dt.manifest["payoff_scale"].get<double>());
    dt.test_rms = dt.manifest.value("test_rms", -1.0);
    dt.dir = dir;
    return dt;
}

}  // namespace

StoredActionModels load_domain_theory(const fs::path& dir, PluginRegistry& registry,
                                const DomainTheoryExpectation& expected, const std::string& context) {
    return load_checked(dir, registry, expected, context, "");
}

DomainTheoryCache::DomainTheoryCache(fs::path root, PluginRegistry& registry)
    : root_(std::move(root)), registry_(registry) {}

StoredActionModels DomainTheoryCache::get(const DomainTheorySettings& settings) {
    const json versions = settings.code_versions(registry_);
    const std::string key = settings.key(versions);
    std::shared_ptr<Entry> entry;
    {
        std::lock_guard lock(mutex_);
        auto& slot = entries_[key];
        if (!slot) slot = std::make_shared<Entry>();
        entry = slot;
    }
    std::lock_guard lock(entry->mutex);
    if (entry->value) {
        StoredActionModels copy = *entry->value;
        copy.trained_now = false;
        return copy;
    }
    const fs::path dir = root_ / key;
    // A published entry (its manifest, written last, is there) is never
    // rewritten by the cache: it is read without the lock, by any number of
    // processes at once. Otherwise one process trains it under the lock,
    // and the others, waiting for the lock, then find it published.
    std::optional<StoredActionModels> dt = load_published(dir, key, settings);
    if (!dt) {
        const FolderLock folder_lock(dir);
        dt = load_published(dir, key, settings);
        if (!dt) dt = train_into(settings, versions, registry_, dir);
    }
    entry->value = std::make_shared<StoredActionModels>(*dt);
    return *dt;
}

std::optional<StoredActionModels> DomainTheoryCache::load_published(const fs::path& dir, const std::string& key,
                                                                    const DomainTheorySettings& settings) {
    if (!fs::exists(dir / "manifest.json")) return std::nullopt;
    const DomainTheoryExpectation expected{settings.env_plugin, settings.env_params, 0, 0};
    StoredActionModels dt = load_checked(dir, registry_, expected, "domain-theory cache", settings.plugin);
    if (dt.manifest.value("key", std::string()) != key)
        throw ConfigError("domain-theory cache: " + dir.string() + " holds another domain theory (key " +
                          dt.manifest.value("key", std::string("?")) + ")");
    return dt;
}

}  // namespace ebnn::experiment
