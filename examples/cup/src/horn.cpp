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

RuleFileError::RuleFileError(std::string file_, int line_, std::string reason_)
    : ConfigError(file_ + ":" + std::to_string(line_) + ": " + reason_),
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

HornTheory HornTheory::parse(std::string_view text, std::string file,
                             const std::vector<std::string>& features) {
    HornTheory theory;
    theory.file_ = std::move(file);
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

    // Acyclic: depth-first search over head -> body predicates, in file order
    // so the reported cycle is deterministic.
    enum class Mark { none, active, done };
    std::map<std::string, Mark, std::less<>> mark;
    std::vector<const Rule*> path;  // rules on the current search path
    auto visit = [&](auto&& self, const std::string& predicate) -> void {
        mark[predicate] = Mark::active;
        for (const auto& rule : theory.rules_) {
            if (rule.head != predicate) continue;
            path.push_back(&rule);
            for (const auto& b : rule.body) {
                if (theory.is_feature(b)) continue;
                const Mark m = mark[b];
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
            }
            path.pop_back();
        }
        mark[predicate] = Mark::done;
    };
    for (const auto& rule : theory.rules_)
        if (mark[rule.head] == Mark::none) visit(visit, rule.head);
    return theory;
}

HornTheory HornTheory::load(const std::filesystem::path& path, const std::vector<std::string>& features) {
    return parse(read_file(path), path.string(), features);
}

bool HornTheory::is_feature(std::string_view name) const { return features_.find(name) != features_.end(); }

bool HornTheory::has_rules_for(std::string_view head) const {
    return std::any_of(rules_.begin(), rules_.end(), [&](const Rule& r) { return r.head == head; });
}

}  // namespace ebnn::cup
