#pragma once
// The EBNN half of the tutorial (paper §2.3-2.4, Fig. 5): the target network
// f learned from n examples by backprop (values only) and by EBNN (values and
// the explanation's slopes, weighted per example by an arbitration policy),
// averaged over seeds.
#include <ostream>
#include <string>
#include <vector>

#include "cup/config.hpp"
#include "cup/features.hpp"
#include "ebnn/arbitration.hpp"
#include "ebnn/experiment/statistics.hpp"
#include "ebnn/explanation.hpp"
#include "ebnn/registry.hpp"
#include "ebnn/training_set.hpp"

namespace ebnn::cup {

struct Metrics {
    double accuracy = 0.0;  ///< share of test objects classified right (output > 0.5)
    double rms = 0.0;       ///< RMS error against the 0.8/0.2 code of is_cup
};

struct TestSet {
    Matrix inputs;  ///< 10 x n
    Vector codes;   ///< 0.8 / 0.2
    std::vector<bool> labels;
};

TestSet make_test_set(std::uint64_t seed, std::size_t n, double positive_fraction);
Metrics evaluate(const DifferentiableModel& model, const TestSet& test);

/// Values only: inputs and is_cup codes.
TrainingSet values_only(const std::vector<CupObject>& objects);

/// FNV-1a over the bytes of `data`'s inputs and value targets (RepeatResult::training_data).
std::uint64_t training_data_hash(const TrainingSet& data);

/// EBNN's explain and analyze steps for every example of `data`: the domain
/// theory explains the example (delta_i, its error against the observed
/// label), the analysis gives the slope target (theory.slope, the Jacobian of
/// the explanation), and alpha_i = policy.alpha(delta_i) weighs it. Returns
/// the mean alpha.
double add_explanation_slopes(TrainingSet& data, const DomainTheory& theory, const ArbitrationPolicy& policy);

struct Summary {
    double mean = 0.0;
    double sd = 0.0;                 ///< sample standard deviation over repeats (0 for one)
    experiment::Interval ci95;       ///< 95 % percentile-bootstrap interval of the mean (statistics.hpp)
};

/// One repeat's outcome for one method at one n, kept so that methods can be
/// compared repeat by repeat (paired.hpp).
struct RepeatResult {
    int repeat = 0;  ///< repeat number (config.first_repeat ...), which fixes its seed
    Metrics metrics;
    double alpha = 0.0;
    /// FNV-1a of the training inputs and value targets (not the slopes): equal
    /// for every method of one repeat and n when they saw the same objects.
    std::uint64_t training_data = 0;
    std::uint64_t init_seed = 0;  ///< the target net's initial-weight seed
};

struct ResultRow {
    std::string method;  ///< "backprop" or a scenario name
    std::size_t n = 0;
    Summary accuracy, rms, alpha;
    std::vector<RepeatResult> repeats;  ///< in the order run
};

struct TheoryQuality {
    std::string theory;  ///< "strong", "weak" or a rule file's name (theory_label)
    std::size_t examples = 0;
    Summary accuracy, rms;
};

struct ExperimentResults {
    std::vector<ResultRow> rows;  ///< backprop first, then scenarios in config order; n ascending
    std::vector<TheoryQuality> theories;

    /// The row of `method` at `n`; throws Error when absent.
    const ResultRow& at(const std::string& method, std::size_t n) const;
};

/// How tables name a scenario's domain theory: "strong", "weak", or the
/// rule file's name.
std::string theory_label(const Scenario& scenario);

/// Runs every repeat: trains the domain theories it needs, then for each n
/// the backprop and EBNN target nets from identical initial weights and data,
/// so that repeat k of every method is a pair (paired.hpp).
/// `progress` (may be null) gets one line per repeat.
ExperimentResults run_experiment(const CupConfig& config, PluginRegistry& registry, std::ostream* progress);

}  // namespace ebnn::cup
