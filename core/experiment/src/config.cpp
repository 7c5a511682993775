#include "ebnn/experiment/config.hpp"

#include <cctype>
#include <charconv>
#include <functional>

#include "config_stages.hpp"
#include "ebnn/error.hpp"
#include "ebnn/json_schema.hpp"

namespace ebnn::experiment {

namespace fs = std::filesystem;
using nlohmann::json;

namespace stages {

// A runnable config: each variant with every block it may set, resolved, so
// that `ebnn run` on the record makes the same plan.
json resolved_record(const MergedConfig& merged) {
    json variants = json::array();
    for (const auto& v : merged.variants) {
        json shown = {{"name", v.name}};
        for (const char* key : {"domain_theory", "q_function", "arbitration", "learner", "evaluation"})
            if (v.config.contains(key)) shown[key] = v.config[key];
        variants.push_back(shown);
    }
    json record = merged.base;
    record["variants"] = variants;
    return record;
}

}  // namespace stages

namespace {

using VariantStage = std::function<void(VariantPlan&, stages::MergedVariant&)>;

void for_each_variant(ExperimentPlan& plan, stages::MergedConfig& merged, const VariantStage& stage) {
    for (std::size_t i = 0; i < plan.variants.size(); ++i) stage(plan.variants[i], merged.variants[i]);
}

ExperimentPlan make_plan(const json& document, const std::string& label, const fs::path& base_dir,
                         PluginRegistry& registry) {
    stages::MergedConfig merged = stages::merge(document, label);
    ExperimentPlan plan;
    plan.label = label;
    stages::read_experiment_settings(plan, merged.base);
    stages::check_environment(plan, merged, registry);
    plan.variants.resize(merged.variants.size());
    for_each_variant(plan, merged, [&](VariantPlan& v, stages::MergedVariant& m) {
        v.name = m.name;
        v.file_stem = slug(m.name);
        v.origin = m.origin;
        stages::check_q_function(v, m, registry);
        stages::read_settings(v, m);
    });
    for_each_variant(plan, merged, [&](VariantPlan& v, stages::MergedVariant& m) {
        stages::check_conditions(v, m, plan, registry);
    });
    for_each_variant(plan, merged, [&](VariantPlan& v, stages::MergedVariant& m) {
        stages::resolve_domain_theory(v, m, plan, base_dir, registry);
    });
    plan.summary = read_summary_settings(merged.base, plan.variants, label);
    stages::check_cache_dir(plan);
    for (const auto& v : plan.variants) stages::build_plugin_objects(plan, v, registry);
    plan.resolved = stages::resolved_record(merged);
    return plan;
}

}  // namespace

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

json load_shipped_schema(const std::string& file_name) {
    const fs::path file = schema_dir() / file_name;
    json s = load_json_file(file);
    check_schema(s, file.string());
    return s;
}

const json& experiment_schema() {
    static const json schema = load_shipped_schema("experiment.schema.json");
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

ExperimentPlan load_experiment(const fs::path& file, PluginRegistry& registry) {
    return load_experiment(file, registry, ConfigOverrides{});
}

ExperimentPlan load_experiment(const fs::path& file, PluginRegistry& registry, const ConfigOverrides& overrides) {
    const json document = apply_overrides(load_json_file(file), overrides);
    auto plan = parse_experiment(document, overrides.label(file.string()), file.parent_path(), registry);
    plan.file = file;
    if (plan.name.empty()) plan.name = file.stem().string();
    plan.resolved["name"] = plan.name;
    return plan;
}

ExperimentPlan parse_experiment(const json& document, const std::string& label, const fs::path& base_dir,
                                PluginRegistry& registry) {
    try {
        return make_plan(document, label, base_dir, registry);
    } catch (const json::exception& e) {
        // Every value is schema-checked before it is read; should one slip
        // through, it is still the config's fault, not an internal error.
        throw ConfigError(label + ": " + e.what());
    }
}

}  // namespace ebnn::experiment
