#pragma once
// Trained domain theories on disk: a folder with manifest.json (environment,
// dimensions, training settings, seed, test RMS, the versions of the code
// that trained it) and one model file per action (ebnn::save_model_file). A
// cache keyed by the resolved settings and those versions lets a sweep train
// every domain theory once, even across threads, configs and processes,
// and never reuses action models an older build trained.
//
// A folder is written under an exclusive lock (a `flock` on its
// `.ebnn-write.lock`, which stays behind, empty): one writer at a time, across
// processes. The manifest goes last and is removed before a rewrite, so its
// presence means the folder is complete. Temporary files a killed writer
// left behind are never read (only the files the manifest names are), and
// the next writer of that folder deletes them: while it holds the lock, no
// live writer can own them.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "ebnn/plugin.hpp"
#include "ebnn/rl/action_models.hpp"

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::experiment {

inline constexpr int kDomainTheoryFormat = 1;

/// Everything a trained domain theory depends on.
struct DomainTheorySettings {
    std::string env_plugin;
    nlohmann::json env_params;  ///< resolved
    std::string plugin;         ///< approximator of the action models
    nlohmann::json params;      ///< resolved
    int examples_per_action = 1000;
    int test_examples_per_action = 2000;
    int walk_length = 20;
    double payoff_scale = 100.0;
    std::uint64_t seed = 0;  ///< the run's "domain_theory" stream

    nlohmann::json to_json() const;
    /// The code that trains it: {"ebnn": kVersion, "plugin_api": N,
    /// "plugins": {"<name>": "<version>"}} for the environment and the
    /// approximator plugin (PluginRegistry::info; loads them).
    nlohmann::json code_versions(PluginRegistry& registry) const;
    /// Hex digest of to_json() and `code_versions`: the cache key.
    std::string key(const nlohmann::json& code_versions) const;
};

/// The action models of a learned domain theory as the store holds them:
/// the models with the record of their training (manifest, test RMS, folder).
/// Named for what it is, so that "domain theory" keeps the one meaning of
/// ebnn::DomainTheory (ebl: what explains an example with a value, a slope
/// and an error); these models become one through the chain of Eq. 7.
struct StoredActionModels {
    std::shared_ptr<const rl::ActionModels> models;
    nlohmann::json manifest;
    double test_rms = 0.0;
    std::filesystem::path dir;
    bool trained_now = false;  ///< false: loaded from disk
};

/// The spec of action `action`'s model (input obs_dim, output obs_dim + 1).
ApproximatorSpec action_model_spec(const DomainTheorySettings& settings, Index observation_dim, int action);

/// Sample, train, measure and save into `dir` (atomically per file, the
/// manifest last, under the folder's lock; see above).
StoredActionModels train_domain_theory(const DomainTheorySettings& settings, PluginRegistry& registry,
                                 const std::filesystem::path& dir);

/// What a domain theory must fit to be used.
struct DomainTheoryExpectation {
    std::string env_plugin;
    nlohmann::json env_params;
    long long observation_dim = 0;
    int action_count = 0;
};

/// "\n    /key: trained with X, the experiment has Y" per parameter that
/// differs between the environment parameters `saved` and `wanted`.
std::string param_differences(const nlohmann::json& saved, const nlohmann::json& wanted);

/// Read manifest.json of `dir` and check it: ConfigError naming `context`
/// for a missing manifest or another environment, DimensionError for other
/// dimensions, ModelFileError naming the file and the key for a malformed
/// manifest (a field of the wrong type, a plugin named by a path, a model
/// file name that is not a plain name inside the folder). Does not load the
/// models.
nlohmann::json read_domain_theory_manifest(const std::filesystem::path& dir,
                                           const DomainTheoryExpectation& expected, const std::string& context);

/// Check and load a saved domain theory; every model file must resolve to a
/// file inside `dir` and have the manifest's dimensions (checked before the
/// model is built).
StoredActionModels load_domain_theory(const std::filesystem::path& dir, PluginRegistry& registry,
                                const DomainTheoryExpectation& expected, const std::string& context);

/// Train-once cache: get() returns the domain theory for `settings`, loading
/// it from `root/<key>` if it was saved before, training it otherwise.
/// Thread-safe; concurrent requests for one key train it once, also from
/// processes that share `root` (the ranks of an MPI job, on several hosts
/// if the file system has locks): one trains, the others wait for its
/// lock, then load what it published. A published folder is read without
/// the lock.
class DomainTheoryCache {
public:
    DomainTheoryCache(std::filesystem::path root, PluginRegistry& registry);
    StoredActionModels get(const DomainTheorySettings& settings);

private:
    /// The entry in `dir` if its manifest is there (it is complete).
    std::optional<StoredActionModels> load_published(const std::filesystem::path& dir, const std::string& key,
                                                     const DomainTheorySettings& settings);

    struct Entry {
        std::mutex mutex;
        std::shared_ptr<StoredActionModels> value;
    };
    std::filesystem::path root_;
    PluginRegistry& registry_;
    std::mutex mutex_;
    std::map<std::string, std::shared_ptr<Entry>> entries_;
};

}  // namespace ebnn::experiment
