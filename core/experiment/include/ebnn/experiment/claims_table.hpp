#pragma once
// The rows of `ebnn claims` as files and text: claims.csv (one row per
// variant x baseline, columns documented in docs/statistics.md; the one
// format other programs' claim rows come in too, read back by
// parse_claims_csv), a Markdown table for a README and the table printed
// on stdout.
#include <filesystem>
#include <string>
#include <vector>

#include "ebnn/experiment/claims.hpp"

namespace ebnn::experiment {

/// The CSV header line's columns, in order (stable: scripts read them by name).
const std::vector<std::string>& claims_csv_columns();

/// Header and one line per row; numbers at full precision, empty where a
/// value does not apply (no Wilcoxon test for a ratio, no reached count
/// for a measure without levels).
std::string claims_csv(const std::vector<ClaimRow>& rows);

/// The rows of a claims.csv text (`label` names it in errors), as
/// claims_csv wrote them: writing them again gives the same text. Strict:
/// throws Error "<label>: line N: ..." for a header that is not
/// claims_csv_columns(), a line with another number of fields, or a
/// field that is not what its column holds (a number, a count, an
/// expectation, a comparison, a Wilcoxon method, a verdict).
std::vector<ClaimRow> parse_claims_csv(const std::string& text, const std::string& label);

/// The rows of a claims.csv file, as parse_claims_csv.
std::vector<ClaimRow> read_claims_csv(const std::filesystem::path& file);

/// One Markdown table: figure, claim, variant, baseline, statistic [CI],
/// paired difference [CI], p, verdict.
std::string claims_markdown(const std::vector<ClaimRow>& rows);

/// One line per claim and baseline, for a README: the claim, what it was
/// compared with, the result (with one variant its statistic, the paired
/// difference or ratio with its interval and p; with several, the range of
/// those estimates) and the verdict (with several variants, how many rows
/// hold, do not hold or are inconclusive). Claims in file order, baselines
/// in the order they first appear.
std::string claims_verdicts_markdown(const std::vector<ClaimRow>& rows);

/// The table printed by the command: claim id, variant, baseline, the
/// comparison with its interval, p and the verdict.
std::string claims_text(const std::vector<ClaimRow>& rows);

}  // namespace ebnn::experiment
