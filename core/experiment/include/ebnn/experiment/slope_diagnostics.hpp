#pragma once
// The slope oracle's diagnostics (config "diagnostics": {"slopes": true}):
// per replayed example delta, alpha, the extracted target slope g and the
// true one g* (rl/true_slopes.hpp), and how well delta ranks the slope error.
// Files in the run folder, each written atomically:
//   runs/<unit>-slopes.csv            one row per example of every `every`-th replay
//   runs/<unit>-slope-correlation.json  that unit's Spearman rho(delta, |P g - g*|)
//   slope-correlation.csv             per variant: the mean rho over its units
//                                     with a 95 % bootstrap interval
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "ebnn/experiment/run_folder.hpp"
#include "ebnn/rl/learner.hpp"

namespace ebnn::experiment {

/// One unit's records, kept as they arrive.
class SlopeTable {
public:
    void add(const rl::SlopeRecord& record);
    bool empty() const { return rows_.empty(); }
    /// Header + one line per record.
    std::string csv() const;
    /// {"examples", "spearman_delta_slope_error", "mean_delta", "mean_alpha",
    ///  "mean_slope_error", "mean_true_slope_norm"} (a NaN rho is null).
    nlohmann::json correlation() const;

private:
    std::vector<rl::SlopeRecord> rows_;
};

/// Writes the unit's two files when `table` has records.
void write_slope_diagnostics(const std::filesystem::path& dir, const Unit& unit, const SlopeTable& table);

/// slope-correlation.csv from the units' correlation files (a unit without
/// one, e.g. of an induction variant, is left out; a variant without any too).
void write_slope_correlation_summary(const std::filesystem::path& dir, const std::vector<Unit>& units);

}  // namespace ebnn::experiment
