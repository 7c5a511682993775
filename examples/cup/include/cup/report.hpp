#pragma once
// Presenting the EBNN results: the chain's explanation of one example, a
// text table, CSV, and a gnuplot figure.
#include <filesystem>
#include <ostream>
#include <string>

#include "cup/domain_theory.hpp"
#include "cup/experiment.hpp"

namespace ebnn::cup {

/// f1, f2, f3 and the chain's value for one example, its slopes per feature
/// (the chain rule through sequence/parallel), and their largest deviation
/// from central finite differences of the chain.
void print_chain_explanation(std::ostream& out, const NeuralDomainTheory& theory, const LabelledObject& example,
                             int index);

/// n vs accuracy / RMS (mean over repeats) for backprop and every scenario.
std::string results_table(const ExperimentResults& results, const CupConfig& config);

/// One line per (method, n): means and standard deviations.
std::string results_csv(const ExperimentResults& results);

/// Writes results.gp and, when gnuplot is on the PATH, results.png into
/// `dir` (atomically). Without gnuplot, warns on `log` and returns false.
bool write_plot(const std::filesystem::path& dir, const ExperimentResults& results, const CupConfig& config,
                std::ostream& log);

}  // namespace ebnn::cup
