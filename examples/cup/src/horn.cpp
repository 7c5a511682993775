#include "cup/horn.hpp"

#include <algorithm>
#include <cctype>
#include <map>

#include "ebnn/files.hpp"

namespace ebnn::cup {

std::string to_string(const Rule& rule) {
    std::string s = rule.head + " :- ";
    for (std::size_t i = 0; i < rule.body.size(); ++i) s += (i ? ", " : "") + rule.body[i];
    return s + ".";
}

namespace {
// "<file>:<line>: <reason>", or "<file>: <reason>" without a line (built by
// appending: `":" + std::to_string(...)` trips GCC 12's -Wrestrict).
std::string located(const std::string& file, int line, const std::string& reason) {
    std::string s = file;
    if (line > 0) s.append(":").append(std::to_string(line));
    return s.append(": ").append(reason);
}
}  // namespace

RuleFileError::RuleFileError(std::string file_, int line_, std::string reason_)
    : ConfigError(located(file_, line_, reason_)),
      file(std::move(file_)),
      line(line_),
      reason(std::move(reason_)) {}

namespace {

struct Token {
    enum Kind { name, neck, comma, period, end } kind;
    std::string text;
    int line;
};

std::string describe(const Token& t) {
    switch (t.kind) {
        case Token::name: return "'" + t.text + "'";
        case Token::neck: return "':-'";
        case Token::comma: return "','";
        case Token::period: return "'.'";
        case Token::end: return "end of file";
    }
    return "?";
}

std::vector<Token> tokenize(std::string_view text, const std::string& file) {
    std::vector<Token> tokens;
    int line = 1;
    for (std::size_t i = 0; i < text.size();) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
            ++i;
        } else if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
        } else if (c == '%') {
            while (i < text.size() && text[i] != '\n') ++i;
        } else if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
            const std::size_t start = i;
            while (i < text.size() && (std::isalnum(static_cast<unsigned char>(text[i])) || text[i] == '_')) ++i;
            tokens.push_back({Token::name, std::string(text.substr(start, i - start)), line});
        } else if (c == ':' && i + 1 < text.size() && text[i + 1] == '-') {
            tokens.push_back({Token::neck, ":-", line});
            i += 2;
        } else if (c == ',') {
            tokens.push_back({Token::comma, ",", line});
            ++i;
        } else if (c == '.') {
            tokens.push_back({Token::period, ".", line});
            ++i;
        } else {
            throw RuleFileError(file, line, std::string("syntax error: unexpected character '") + c + "'");
        }
    }
    tokens.push_back({Token::end, "", line});
    return tokens;
}

}  // namespace

HornTheory HornTheory::parse(std::string_view text, std::string file, const std::vector<std::string>& features,
                             const RuleLimits& limits) {
    HornTheory theory;
    theory.file_ = std::move(file);
    if (text.size() > limits.max_file_bytes)
        throw RuleFileError(theory.file_, 0,
                            "the rule file is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                                std::to_string(limits.max_file_bytes) + " (kMaxRuleFileBytes)");
    theory.features_.insert(features.begin(), features.end());
    const auto tokens = tokenize(text, theory.file_);

    // Syntax: clause := name ':-' name (',' name)* '.'
    std::vector<std::vector<int>> literal_lines;
    std::size_t pos = 0;
    auto expect = [&](Token::Kind kind, const std::string& what) -> const Token& {
        const Token& t = tokens[pos];
        if (t.kind != kind)
            throw RuleFileError(theory.file_, t.line, "syntax error: expected " + what + ", found " + describe(t));
        ++pos;
        return t;
    };
    while (tokens[pos].kind != Token::end) {
        Rule rule;
        const Token& head = expect(Token::name, "a rule head (a predicate name)");
        if (theory.rules_.size() == limits.max_rules)
            throw RuleFileError(theory.file_, head.line,
                                "more than " + std::to_string(limits.max_rules) +
                                    " rules, the limit of a rule file (kMaxRules)");
        rule.head = head.text;
        rule.line = head.line;
        expect(Token::neck, "':-' after the head '" + head.text + "' (facts come from the example, not the rule file)");
        std::vector<int> lines;
        for (;;) {
            const Token& literal = expect(Token::name, "a predicate name in the body of '" + rule.head + "'");
            rule.body.push_back(literal.text);
            lines.push_back(literal.line);
            if (tokens[pos].kind == Token::comma) {
                ++pos;
                continue;
            }
            expect(Token::period, "',' or '.' after '" + literal.text + "'");
            break;
        }
        theory.by_head_[rule.head].push_back(theory.rules_.size());
        theory.rules_.push_back(std::move(rule));
        literal_lines.push_back(std::move(lines));
    }

    // Meaning: heads are not features, every body predicate is defined.
    for (const auto& rule : theory.rules_)
        if (theory.is_feature(rule.head))
            throw RuleFileError(theory.file_, rule.line,
                                "'" + rule.head + "' is a feature of the example and cannot be a rule head");
    for (std::size_t r = 0; r < theory.rules_.size(); ++r) {
        const auto& rule = theory.rules_[r];
        for (std::size_t k = 0; k < rule.body.size(); ++k)
            if (!theory.is_feature(rule.body[k]) && !theory.has_rules_for(rule.body[k]))
                throw RuleFileError(theory.file_, literal_lines[r][k],
                                    "undefined predicate '" + rule.body[k] + "' in the body of '" + rule.head +
                                        "' (neither a feature nor the head of any rule)");
    }

    // Acyclic and not too deep: depth-first search over head -> body
    // predicates, in file order so the reported cycle is deterministic. A
    // predicate's depth is the most rules a chain from it down to the features
    // uses (a rule over features only: 1). The search path is a chain too, so
    // bounding both keeps this recursion, and the prover's, within max_depth.
    enum class Mark { none, active, done };
    struct State {
        Mark mark = Mark::none;
        int depth = 0;
    };
    std::map<std::string, State, std::less<>> state;
    std::vector<const Rule*> path;  // rules on the current search path
    auto too_deep = [&](const Rule& rule) {
        return RuleFileError(theory.file_, rule.line,
                             "the rules under '" + rule.head + "' nest more than " +
                                 std::to_string(limits.max_depth) +
                                 " deep (a proof of it would chain more rules than the limit, kMaxRuleDepth)");
    };
    auto visit = [&](auto&& self, const std::string& predicate) -> void {
        state[predicate].mark = Mark::active;
        int depth = 0;
        for (const std::size_t index : theory.rules_for(predicate)) {
            const Rule& rule = theory.rules_[index];
            path.push_back(&rule);
            if (path.size() > static_cast<std::size_t>(limits.max_depth)) throw too_deep(*path.front());
            for (const auto& b : rule.body) {
                if (theory.is_feature(b)) {
                    depth = std::max(depth, 1);
                    continue;
                }
                const Mark m = state[b].mark;
                if (m == Mark::active) {
                    // The cycle runs from the first rule on the path whose head is b.
                    auto first = std::find_if(path.begin(), path.end(), [&](const Rule* p) { return p->head == b; });
                    std::string chain;
                    for (auto it = first; it != path.end(); ++it)
                        chain += (*it)->head + " (line " + std::to_string((*it)->line) + ") -> ";
                    throw RuleFileError(theory.file_, (*first)->line,
                                        "cycle in the rules: " + chain + b +
                                            "; a Horn domain theory for EBL must be acyclic");
                }
                if (m == Mark::none) self(self, b);
                depth = std::max(depth, 1 + state[b].depth);
                if (depth > limits.max_depth) throw too_deep(rule);
            }
            path.pop_back();
        }
        state[predicate] = {Mark::done, depth};
    };
    for (const auto& rule : theory.rules_)
        if (state[rule.head].mark == Mark::none) visit(visit, rule.head);
    return theory;
}

HornTheory HornTheory::load(const std::filesystem::path& path, const std::vector<std::string>& features,
                            const RuleLimits& limits) {
    // read_file refuses what is not a regular file (a FIFO would block, /dev/zero never end)
    // and a file past the limit before reading it.
    return parse(read_file(path, limits.max_file_bytes), path.string(), features, limits);
}

bool HornTheory::is_feature(std::string_view name) const { return features_.find(name) != features_.end(); }

bool HornTheory::has_rules_for(std::string_view head) const { return by_head_.find(head) != by_head_.end(); }

const std::vector<std::size_t>& HornTheory::rules_for(std::string_view head) const {
    static const std::vector<std::size_t> none;
    const auto it = by_head_.find(head);
    return it == by_head_.end() ? none : it->second;
}

}  // namespace ebnn::cup
