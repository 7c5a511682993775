#pragma once
// The "summary" block of an experiment config: how the summary judges runs
// and which variant the others are compared with (docs/statistics.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ebnn::experiment {

struct VariantPlan;

struct SummarySettings {
    /// A run "never takes off" when its test success stays below this in every episode.
    double take_off_threshold = 0.1;
    /// The variant every other is compared with; empty: the first variant
    /// whose arbitration is induction, if there is one.
    std::string baseline;
};

/// The settings of `config`'s "summary" block (schema-valid; a missing
/// block or key: the defaults). With `variants`, a baseline that names none
/// of them is refused (ConfigError naming `label`: /summary/baseline).
SummarySettings read_summary_settings(const nlohmann::json& config, const std::vector<VariantPlan>& variants,
                                      const std::string& label);

/// The baseline the summary uses: `settings.baseline` if a variant has that
/// name, else (unset) the first induction variant; empty: none.
std::string baseline_variant(const SummarySettings& settings, const std::vector<VariantPlan>& variants);

}  // namespace ebnn::experiment
