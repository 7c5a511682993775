// Stage 1 of parse_experiment: the document against the schema, defaults
// filled in, every variant merged into the base and validated, variant
// names that cannot share a run folder refused; the settings of the whole
// experiment (name, seeds, threads, cache folder) read from the base.
#include <string>

#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/json_schema.hpp"

namespace ebnn::experiment::stages {

using nlohmann::json;

namespace {

// Blocks a variant may override, in the order they are merged.
constexpr const char* kVariantBlocks[] = {"domain_theory", "q_function", "arbitration", "learner", "evaluation"};

MergedVariant merge_variant(const json& base, const json& entry, std::size_t index, bool listed,
                            const std::string& label) {
    MergedVariant v;
    v.label = label;
    v.name = entry.at("name").get<std::string>();
    if (listed) v.overrides = entry;
    for (const auto& [key, value] : base.items()) v.origin[key] = "/" + key;
    v.config = base;
    for (const char* key : kVariantBlocks) {
        if (!entry.contains(key)) continue;
        v.origin[key] = "/variants/" + std::to_string(index) + "/" + key;
        const json& patch = entry[key];
        // Another plugin's params have nothing to inherit from the base block.
        if (patch.contains("plugin") && patch["plugin"] != v.config[key].value("plugin", json()))
            v.config[key] = patch;
        else
            v.config[key].merge_patch(patch);
    }
    v.config = with_defaults(v.config, experiment_schema());
    validate_json(v.config, experiment_schema(), label + " (variant '" + v.name + "')");
    return v;
}

// Results go to runs/<slug>-seed<seed>.csv: two names with one slug would
// silently overwrite each other's files.
void check_names(const std::vector<MergedVariant>& variants, const std::string& label) {
    for (std::size_t i = 0; i < variants.size(); ++i)
        for (std::size_t j = 0; j < i; ++j) {
            const std::string& name = variants[i].name;
            const std::string& other = variants[j].name;
            const std::string where = label + ": /variants/" + std::to_string(i) + "/name: ";
            if (other == name) throw ConfigError(where + "variant name '" + name + "' is used twice");
            if (slug(other) == slug(name))
                throw ConfigError(where + "variant '" + name + "' and variant '" + other + "' (/variants/" +
                                  std::to_string(j) + "/name) would both write runs/" + slug(name) +
                                  "-seed<seed>.csv (file names keep only letters and digits, in lower case); "
                                  "rename one of them");
        }
}

// A run has one domain-theory cache (see the runner): a variant's own
// cache_dir would be ignored without a word.
void check_cache_dirs(const MergedConfig& merged, const std::string& label) {
    const json& base = merged.base["domain_theory"]["cache_dir"];
    for (std::size_t i = 0; i < merged.variants.size(); ++i) {
        const json& own = merged.variants[i].overrides.value("domain_theory", json::object());
        if (own.is_object() && own.contains("cache_dir") && own["cache_dir"] != base)
            throw ConfigError(label + ": /variants/" + std::to_string(i) +
                              "/domain_theory/cache_dir: the domain-theory cache is one folder for the whole "
                              "experiment; set it in /domain_theory/cache_dir");
    }
}

}  // namespace

std::string MergedVariant::at(const std::string& block, const std::string& key) const {
    const bool own = overrides.contains(block) && overrides[block].is_object() && overrides[block].contains(key);
    return label + ": " + (own ? origin.at(block) : "/" + block) + "/" + key;
}

std::string MergedVariant::at(const std::string& block) const { return label + ": " + origin.at(block); }

MergedConfig merge(const json& document, const std::string& label) {
    const json& schema = experiment_schema();
    validate_json(document, schema, label);
    MergedConfig merged;
    merged.base = document;
    merged.base.erase("variants");
    merged.base = with_defaults(merged.base, schema);

    const bool listed = document.contains("variants") && !document["variants"].empty();
    json entries = document.value("variants", json::array());
    if (entries.empty()) {
        const auto name = merged.base["name"].get<std::string>();
        entries.push_back({{"name", name.empty() ? "main" : name}});
    }
    for (std::size_t i = 0; i < entries.size(); ++i)
        merged.variants.push_back(merge_variant(merged.base, entries[i], i, listed, label));
    check_names(merged.variants, label);
    check_cache_dirs(merged, label);
    return merged;
}

void read_experiment_settings(ExperimentPlan& plan, const json& base) {
    plan.name = base["name"].get<std::string>();
    for (std::size_t i = 0; i < base["seeds"].size(); ++i)
        plan.seeds.push_back(static_cast<std::uint64_t>(
            checked_count<std::int64_t>(base["seeds"][i], plan.label + ": /seeds/" + std::to_string(i))));
    plan.threads = checked_count<int>(base["threads"], plan.label + ": /threads");
    plan.cache_dir = base["domain_theory"]["cache_dir"].get<std::string>();
    plan.diagnostics.slopes = base["diagnostics"]["slopes"].get<bool>();
    plan.diagnostics.every = checked_count<int>(base["diagnostics"]["every"], plan.label + ": /diagnostics/every");
}

}  // namespace ebnn::experiment::stages
