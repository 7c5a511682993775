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
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "ebnn/error.hpp"

namespace ebnn::cup {

struct Rule {
    std::string head;
    std::vector<std::string> body;
    int line = 0;  ///< where the clause starts in its file; 0 for learned rules
};

/// `head :- a, b.`
std::string to_string(const Rule& rule);

/// A refused rule file. what() is "<file>:<line>: <reason>".
struct RuleFileError : ConfigError {
    RuleFileError(std::string file, int line, std::string reason);
    std::string file;
    int line;
    std::string reason;
};

class HornTheory {
public:
    /// Parse and check `text`; `file` names it in errors and rule references.
    static HornTheory parse(std::string_view text, std::string file,
                            const std::vector<std::string>& features);
    static HornTheory load(const std::filesystem::path& path, const std::vector<std::string>& features);

    const std::vector<Rule>& rules() const { return rules_; }
    const std::string& file() const { return file_; }
    bool is_feature(std::string_view name) const;
    bool has_rules_for(std::string_view head) const;

private:
    std::string file_;
    std::vector<Rule> rules_;
    std::set<std::string, std::less<>> features_;
};

}  // namespace ebnn::cup
