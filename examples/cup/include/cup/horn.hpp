#pragma once
// Horn-clause domain theories read from a rule file in Prolog-like syntax:
//
//   % comment to the end of the line
//   is_cup :- is_liftable, holds_liquid.
//
// A clause is `head :- body, body, ... .` and may span lines. A body
// predicate must be a feature (a fact of the example) or the head of some
// rule; heads may not be features; the rule graph must be acyclic. Every
// violation is refused with file, line and reason.
//
// A rule file is also bounded (RuleLimits): its size, its number of rules and
// how deeply its rules nest. Within these bounds parsing and proving take
// time and memory polynomial in the file (see ebl.hpp for the tabled prover),
// so a generated or hostile file is refused or handled in well under a second.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "ebnn/error.hpp"

namespace ebnn::cup {

/// Largest rule file read (1 MiB). The shipped theories are under 1 KiB.
inline constexpr std::uintmax_t kMaxRuleFileBytes = std::uintmax_t{1} << 20;
/// Most rules in one file. Symbolic domain theories written by hand have tens.
inline constexpr std::size_t kMaxRules = 10000;
/// Deepest nesting of rules: the longest chain head -> body -> ... -> feature
/// counts at most this many rules. It bounds the recursion of the checks and
/// the prover and the indentation of a printed proof. cup.rules has depth 2.
inline constexpr int kMaxRuleDepth = 100;

struct RuleLimits {
    std::uintmax_t max_file_bytes = kMaxRuleFileBytes;
    std::size_t max_rules = kMaxRules;
    int max_depth = kMaxRuleDepth;
};

struct Rule {
    std::string head;
    std::vector<std::string> body;
    int line = 0;  ///< where the clause starts in its file; 0 for learned rules
};

/// `head :- a, b.`
std::string to_string(const Rule& rule);

/// A refused rule file. what() is "<file>:<line>: <reason>", or
/// "<file>: <reason>" (line 0) for the file as a whole, e.g. its size.
struct RuleFileError : ConfigError {
    RuleFileError(std::string file, int line, std::string reason);
    std::string file;
    int line;
    std::string reason;
};

class HornTheory {
public:
    /// Parse and check `text`; `file` names it in errors and rule references.
    static HornTheory parse(std::string_view text, std::string file, const std::vector<std::string>& features,
                            const RuleLimits& limits = {});
    /// Reads a regular file of at most limits.max_file_bytes, then parses it.
    static HornTheory load(const std::filesystem::path& path, const std::vector<std::string>& features,
                           const RuleLimits& limits = {});

    const std::vector<Rule>& rules() const { return rules_; }
    const std::string& file() const { return file_; }
    bool is_feature(std::string_view name) const;
    bool has_rules_for(std::string_view head) const;
    /// Indices into rules() of the rules for `head`, in file order.
    const std::vector<std::size_t>& rules_for(std::string_view head) const;

private:
    std::string file_;
    std::vector<Rule> rules_;
    std::set<std::string, std::less<>> features_;
    // head -> its rules, so that lookups do not scan the whole file (which
    // made checking and proving quadratic in the number of rules).
    std::map<std::string, std::vector<std::size_t>, std::less<>> by_head_;
};

}  // namespace ebnn::cup
