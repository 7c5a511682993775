#pragma once
// CLAIMS.json for `ebnn claims`: validated by schemas/claims.schema.json,
// then read into Claims (claims.hpp). Errors name the file, the JSON path
// and what was expected.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/experiment/claims.hpp"

namespace ebnn::experiment {

/// The claims of `document` (`label` names it in errors). Throws
/// ConfigError naming the label and the JSON path for a document that
/// breaks the schema, an id used twice or a variant that is also a baseline.
std::vector<Claim> parse_claims(const nlohmann::json& document, const std::string& label);

/// The claims of a file, as parse_claims.
std::vector<Claim> read_claims(const std::filesystem::path& file);

}  // namespace ebnn::experiment
