#pragma once
// Presenting the EBNN results: the chain's explanation of one example, a
// text table, CSV, and a gnuplot figure.
#include <filesystem>
#include <ostream>
#include <string>

#include "cup/domain_theory.hpp"
#include "cup/experiment.hpp"
#include "cup/paired.hpp"

namespace ebnn::cup {

/// f1, f2, f3 and the chain's value for one example, its slopes per feature
/// (the chain rule through sequence/parallel), and their largest deviation
/// from central finite differences of the chain.
void print_chain_explanation(std::ostream& out, const NeuralDomainTheory& theory, const LabelledObject& example,
                             int index);

/// n vs accuracy / RMS (mean over repeats) for backprop and every scenario,
/// then per method the 95 % intervals and, per scenario, the paired
/// difference from backprop with its interval, Wilcoxon p and verdict.
std::string results_table(const ExperimentResults& results, const CupConfig& config);

/// One line per (method, n): means, standard deviations, 95 % intervals.
std::string results_csv(const ExperimentResults& results);

/// One line per (scenario, n): the paired difference from backprop of
/// accuracy and RMS (paired_vs_backprop) and the verdict on "more accurate".
std::string paired_csv(const std::vector<PairedRow>& paired);

/// One line per (method, n, repeat): what the pairs are made of.
std::string repeats_csv(const ExperimentResults& results);

/// "repeat 1" or "repeats 31-60": the repeat numbers a config runs.
std::string repeat_range(const CupConfig& config);

/// Writes results.gp and, when gnuplot is on the PATH, results.png into
/// `dir` (atomically). Without gnuplot, warns on `log` and returns false.
bool write_plot(const std::filesystem::path& dir, const ExperimentResults& results, const CupConfig& config,
                std::ostream& log);

}  // namespace ebnn::cup
