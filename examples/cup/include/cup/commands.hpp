#pragma once
// The subcommands of ebnn-cup, as functions (the CLI only parses flags).
#include <filesystem>
#include <optional>
#include <ostream>

#include "cup/config.hpp"

namespace ebnn::cup {

/// Symbolic EBL with the config's correct theory, then with each faulty
/// one (or only with `rules_override`). Returns the text it printed.
std::string run_ebl_command(const CupConfig& config, const std::optional<std::filesystem::path>& rules_override,
                            std::ostream& out);

/// The chain's explanation of one example and the backprop-vs-EBNN
/// experiment; writes config.json, chain.txt, results.{txt,csv,gp,png},
/// paired.csv, repeats.csv and claims.csv into config.output_dir. Returns the
/// text it printed.
std::string run_ebnn_command(const CupConfig& config, std::ostream& out);

}  // namespace ebnn::cup
