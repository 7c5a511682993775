#pragma once
// Changes to an experiment config given on the command line (`ebnn run
// --set/--episodes/--seeds/--sweep`), applied to the document before it is
// read, so that the schema and every check judge the result exactly as they
// judge a file, and config.resolved.json records what ran.
//
// A PATH is dotted (learner.exploration.epsilon, variants.1.learner.episodes)
// or a JSON pointer (/learner/episodes). A VALUE is JSON (5, 0.1, true,
// [15], {"hidden": [15]}, "text"); what does not parse as JSON is a string
// (--set arbitration.policy=induction).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ebnn::experiment {

struct ConfigOverrides {
    std::vector<std::string> sets;    ///< "PATH=VALUE", applied in order
    std::optional<int> episodes;      ///< learner.episodes of the base and of every variant that sets its own
    std::vector<std::uint64_t> seeds;  ///< empty: the config's
    /// "PATH=V1,V2,...": every variant becomes one per value (PATH inside the
    /// variant's blocks), named "<variant> PATH=V"; several form a grid.
    std::vector<std::string> sweeps;

    bool empty() const { return sets.empty() && !episodes && seeds.empty() && sweeps.empty(); }
    /// How errors name the config with these changes: "exp.json (with --set a=1)".
    std::string label(const std::string& file_label) const;
};

/// `path` (dotted or a JSON pointer) as a JSON pointer; ConfigError naming `option` if malformed.
nlohmann::json::json_pointer override_pointer(const std::string& path, const std::string& option);

/// The document with the overrides applied: sets, then episodes and seeds,
/// then sweeps. Throws ConfigError naming the option and the path (e.g.
/// "--set learner.episodes.x=1: /learner/episodes is a number, not an object").
nlohmann::json apply_overrides(nlohmann::json document, const ConfigOverrides& overrides);

}  // namespace ebnn::experiment
