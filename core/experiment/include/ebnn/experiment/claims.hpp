#pragma once
// The paper's claims as statistics (`ebnn claims`): per claim a measure of
// each run, the variants' and baselines' means with bootstrap intervals,
// the paired difference (or, for the speed-up, the ratio) over the seeds
// both have, and a verdict by the protocol of examples/paper/README.md
// (docs/statistics.md, "Claims"). Pure functions of RunResults: the run
// folders are read by the command (claims_file.hpp reads CLAIMS.json).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ebnn/experiment/results.hpp"
#include "ebnn/experiment/statistics.hpp"

namespace ebnn::experiment {

/// What is measured per run (docs/statistics.md, "Claims").
struct ClaimMeasure {
    enum class Kind {
        mean_test_success,   ///< test success averaged over all episodes
        final_test_success,  ///< ... over the last 10 episodes (as the summary)
        episodes_to_level,   ///< first episode whose trailing-window mean reaches `level`; never: episodes + 1
        examples_to_level,   ///< training steps up to that episode; never: all steps (a lower bound)
        speedup,             ///< mean over `levels` of baseline examples / variant examples (a ratio)
        condition_success,   ///< the final policy's test success in test world `condition`
        domain_theory_rms,   ///< test RMS of the run's action models
    } kind = Kind::mean_test_success;
    double level = 0.8;                                           ///< *_to_level
    int window = 3;                                               ///< *_to_level, speedup
    std::vector<double> levels{0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};  ///< speedup
    std::string condition;                                        ///< condition_success
    /// speedup: a run that never reaches a level counts with all its steps
    /// (a lower bound), or the pairs where either never does are left out
    /// at that level (levels no pair reaches are left out of the mean).
    enum class Unreached { count, exclude } unreached = Unreached::count;
};

/// The measure's name and settings, e.g. "episodes_to_level(level=0.8,window=3)".
std::string describe(const ClaimMeasure& measure);
/// Whether the measure compares variant and baseline by a ratio (null value 1).
bool is_ratio(const ClaimMeasure& measure);

/// The direction the paper states, read on the paired difference (or ratio).
enum class ClaimExpectation { greater, less, equal, not_less, not_greater };
const char* to_string(ClaimExpectation expect);

enum class ClaimVerdict { holds, does_not_hold, inconclusive };
const char* to_string(ClaimVerdict verdict);

/// The verdict on an interval `ci` of a difference (null value `null`,
/// margin band null ± margin) or of a ratio (band [null / (1 + margin),
/// null * (1 + margin)]). The rules, checked in this order:
///   greater:     holds if lo > null; does not hold if hi < null or the
///                interval lies within the band; else inconclusive
///   less:        mirrored
///   equal:       holds if within the band; does not hold if wholly outside it
///   not_less:    holds if lo > band's lower end; does not hold if hi < null
///   not_greater: mirrored
ClaimVerdict claim_verdict(ClaimExpectation expect, Interval ci, double margin, bool ratio, double null);

/// One claim of CLAIMS.json.
struct Claim {
    std::string id, figure, source, claim;
    std::string run;  ///< run folder name under RUNS_DIR
    /// The baselines' run folder under RUNS_DIR when not `run` (empty: `run`),
    /// e.g. Fig. 17's static alpha against Fig. 15's LOB*, same seeds.
    std::string baseline_run;
    std::vector<std::string> variants;
    std::vector<std::string> baselines;  ///< paired by seed with every variant
    /// A fixed value to compare with: for a difference measure one more row
    /// per variant (its runs against this value); for the speed-up the null
    /// ratio of every row instead of 1.
    std::optional<double> reference;
    ClaimMeasure measure;
    ClaimExpectation expect = ClaimExpectation::greater;
    double margin = 0.05;  ///< in the measure's units; for a ratio, a relative factor
    std::string at;        ///< where it was read, for errors: "claims.json: /claims/3"
};

/// Where a run reaches a success level.
struct LevelReach {
    bool reached = false;
    int episode = 0;      ///< 1-based; episodes + 1 when never reached
    double examples = 0;  ///< training steps up to and including that episode (all steps when never)
};

/// The first episode whose mean test success over the trailing `window`
/// episodes (fewer at the start: the first e when e < window) reaches
/// `level` (up to 1e-9, as examples/paper/summarize.sh).
LevelReach reach_level(const RunResult& run, double level, int window);

/// The measure's value for one run (speedup: the mean over its levels of
/// the examples to each level, the variant's own part of the ratio).
/// Throws Error (prefixed `at`) when the run lacks what it needs (a
/// condition, a domain theory, episodes).
double run_measure(const RunResult& run, const ClaimMeasure& measure, const std::string& at);

/// The speed-up of `variant` over `baseline` on paired runs (the same seed
/// at each index): the mean over levels of mean baseline examples / mean
/// variant examples.
double speedup(const std::vector<const RunResult*>& variant, const std::vector<const RunResult*>& baseline,
               const ClaimMeasure& measure);

/// A mean (or ratio) with its 95 % bootstrap interval.
struct Estimate {
    double value = 0;
    Interval ci;
};

/// What a row says of its claim: the claims.csv columns claim_id to margin.
/// Rows of other programs (the cup example) fill it without a Claim.
struct ClaimHeading {
    std::string id, figure, source, claim;
    std::string run;      ///< the variants' run folder (or what the rows were measured on)
    std::string measure;  ///< describe(measure), or another program's name for it
    ClaimExpectation expect = ClaimExpectation::greater;
    double margin = 0.05;
};
ClaimHeading heading_of(const Claim& claim);

/// One row: a variant against a baseline (or the claim's reference).
struct ClaimRow {
    ClaimHeading claim;
    std::string variant;
    std::string baseline;        ///< a variant name, "<baseline_run>/<name>" from another folder, or "= <reference>"
    bool against_reference = false;
    int variant_runs = 0, baseline_runs = 0;
    Estimate variant_value, baseline_value;      ///< means over each one's runs
    std::optional<int> variant_reached, baseline_reached;  ///< *_to_level and speedup (highest level)
    int pairs = 0;
    bool ratio = false;
    Estimate comparison;                 ///< mean paired difference (variant - baseline), or the ratio
    double null_value = 0;               ///< what "no effect" is: 0, 1 or the reference ratio
    std::optional<WilcoxonResult> test;  ///< none for ratios
    ClaimVerdict verdict = ClaimVerdict::inconclusive;
};

/// Every row of `claim` from the runs of its run folder (`folder` names it
/// in errors): each variant against each baseline, then each variant
/// against the reference. Throws Error naming the claim's JSON path when a
/// variant or baseline has no runs, or a pair shares no seed.
std::vector<ClaimRow> evaluate_claim(const Claim& claim, const std::vector<RunResult>& runs,
                                     const std::string& folder, const BootstrapSettings& settings = {});

/// As above with the baselines' runs from another run folder
/// (Claim::baseline_run), paired with the variants' by seed.
std::vector<ClaimRow> evaluate_claim(const Claim& claim, const std::vector<RunResult>& runs,
                                     const std::string& folder, const std::vector<RunResult>& baseline_runs,
                                     const std::string& baseline_folder, const BootstrapSettings& settings = {});

}  // namespace ebnn::experiment
