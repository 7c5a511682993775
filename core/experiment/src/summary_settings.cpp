#include "ebnn/experiment/summary_settings.hpp"

#include <algorithm>

#include "ebnn/error.hpp"
#include "ebnn/experiment/plan.hpp"

namespace ebnn::experiment {

namespace {

bool has_variant(const std::vector<VariantPlan>& variants, const std::string& name) {
    return std::any_of(variants.begin(), variants.end(), [&](const VariantPlan& v) { return v.name == name; });
}

}  // namespace

SummarySettings read_summary_settings(const nlohmann::json& config, const std::vector<VariantPlan>& variants,
                                      const std::string& label) {
    SummarySettings s;
    const auto block = config.find("summary");
    if (block == config.end() || !block->is_object()) return s;
    if (const auto t = block->find("take_off_threshold"); t != block->end() && t->is_number())
        s.take_off_threshold = t->get<double>();
    if (const auto b = block->find("baseline"); b != block->end() && b->is_string()) s.baseline = b->get<std::string>();
    if (!s.baseline.empty() && !variants.empty() && !has_variant(variants, s.baseline)) {
        std::string names;
        for (const auto& v : variants) names += (names.empty() ? "'" : ", '") + v.name + "'";
        throw ConfigError(label + ": /summary/baseline: no variant is named '" + s.baseline + "' (variants: " +
                          names + ")");
    }
    return s;
}

std::string baseline_variant(const SummarySettings& settings, const std::vector<VariantPlan>& variants) {
    if (!settings.baseline.empty()) return has_variant(variants, settings.baseline) ? settings.baseline : "";
    for (const auto& v : variants)
        if (v.arbitration.policy == ArbitrationSettings::Policy::induction) return v.name;
    return "";
}

}  // namespace ebnn::experiment
