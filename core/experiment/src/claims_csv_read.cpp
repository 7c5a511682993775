// claims.csv read back (claims_table.hpp): the inverse of claims_csv, so
// that rows measured elsewhere (the cup example's) join `ebnn claims`'s.
#include <charconv>
#include <map>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/claims_table.hpp"
#include "ebnn/experiment/csv.hpp"
#include "ebnn/files.hpp"

namespace ebnn::experiment {

namespace {

// One record's fields by column name, and errors naming file, line and column.
class Fields {
public:
    Fields(const CsvRecord& record, const std::string& label) : record_(record), label_(label) {}

    const std::string& text(std::size_t column) const { return record_.fields[column]; }

    [[noreturn]] void refuse(std::size_t column, const std::string& expected) const {
        throw Error(fmt::format("{}: line {}: column '{}': '{}' is not {}", label_, record_.line,
                                claims_csv_columns()[column], text(column), expected));
    }

    double number(std::size_t column) const {
        const std::string& t = text(column);
        double value = 0;
        const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (t.empty() || error != std::errc() || end != t.data() + t.size()) refuse(column, "a number");
        return value;
    }

    int count(std::size_t column) const {
        const std::string& t = text(column);
        int value = 0;
        const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
        if (t.empty() || error != std::errc() || end != t.data() + t.size() || value < 0)
            refuse(column, "a count (a whole number >= 0)");
        return value;
    }

    std::optional<int> optional_count(std::size_t column) const {
        return text(column).empty() ? std::nullopt : std::optional<int>(count(column));
    }

    template <class T>
    T one_of(std::size_t column, const std::map<std::string, T>& names, const std::string& expected) const {
        const auto it = names.find(text(column));
        if (it == names.end()) refuse(column, expected);
        return it->second;
    }

private:
    const CsvRecord& record_;
    const std::string& label_;
};

template <class T, class... Names>
std::map<std::string, T> names_of(Names... values) {
    std::map<std::string, T> out;
    for (T v : {values...}) out.emplace(to_string(v), v);
    return out;
}

enum Column : std::size_t {
    claim_id, figure, source, claim, run, measure, expect, margin, variant, baseline,
    variant_runs, variant_mean, variant_lo, variant_hi, variant_reached,
    baseline_runs, baseline_mean, baseline_lo, baseline_hi, baseline_reached,
    comparison, pairs, estimate, estimate_lo, estimate_hi, null_value, wilcoxon_p, wilcoxon_method, verdict,
    column_count
};

ClaimRow row_of(const Fields& f) {
    using E = ClaimExpectation;
    using V = ClaimVerdict;
    using M = WilcoxonResult::Method;
    static const auto expectations = names_of<E>(E::greater, E::less, E::equal, E::not_less, E::not_greater);
    static const auto verdicts = names_of<V>(V::holds, V::does_not_hold, V::inconclusive);
    static const auto methods = names_of<M>(M::exact, M::normal, M::none);
    static const std::map<std::string, int> comparisons{
        {"difference", 0}, {"ratio", 1}, {"difference_from_reference", 2}};

    ClaimRow r;
    r.claim = {f.text(claim_id), f.text(figure), f.text(source), f.text(claim), f.text(run), f.text(measure),
               f.one_of(expect, expectations, "an expectation (greater, less, equal, not_less, not_greater)"),
               f.number(margin)};
    r.variant = f.text(variant);
    r.baseline = f.text(baseline);
    const int kind = f.one_of(comparison, comparisons, "a comparison (difference, ratio, difference_from_reference)");
    r.ratio = kind == 1;
    r.against_reference = kind == 2;
    r.variant_runs = f.count(variant_runs);
    r.variant_value = {f.number(variant_mean), {f.number(variant_lo), f.number(variant_hi)}};
    r.variant_reached = f.optional_count(variant_reached);
    if (r.against_reference) {
        if (!f.text(baseline_runs).empty()) f.refuse(baseline_runs, "empty (a reference row has no baseline runs)");
    } else {
        r.baseline_runs = f.count(baseline_runs);
    }
    r.baseline_value = {f.number(baseline_mean), {f.number(baseline_lo), f.number(baseline_hi)}};
    r.baseline_reached = f.optional_count(baseline_reached);
    r.pairs = f.count(pairs);
    r.comparison = {f.number(estimate), {f.number(estimate_lo), f.number(estimate_hi)}};
    r.null_value = f.number(null_value);
    if (f.text(wilcoxon_p).empty() != f.text(wilcoxon_method).empty())
        f.refuse(f.text(wilcoxon_p).empty() ? wilcoxon_method : wilcoxon_p,
                 "given alone (wilcoxon_p and wilcoxon_method are both empty or both set)");
    if (!f.text(wilcoxon_p).empty()) {
        WilcoxonResult test;
        test.p_value = f.number(wilcoxon_p);
        test.method = f.one_of(wilcoxon_method, methods, "a Wilcoxon method (exact, normal, none)");
        r.test = test;
    }
    r.verdict = f.one_of(verdict, verdicts, "a verdict (holds, does not hold, inconclusive)");
    return r;
}

}  // namespace

std::vector<ClaimRow> parse_claims_csv(const std::string& text, const std::string& label) {
    const auto records = read_csv_records(text, label);
    const auto& columns = claims_csv_columns();
    static_assert(column_count == 29);
    if (records.empty()) throw Error(label + ": empty; expected the claims.csv header (docs/statistics.md)");
    const auto& header = records.front().fields;
    if (header != columns) {
        std::size_t i = 0;
        while (i < header.size() && i < columns.size() && header[i] == columns[i]) ++i;
        throw Error(fmt::format("{}: line {}: not the claims.csv header (docs/statistics.md, \"claims.csv\"): column {} "
                                "is {}, expected {}",
                                label, records.front().line, i + 1,
                                i < header.size() ? "'" + header[i] + "'" : std::string("missing"),
                                i < columns.size() ? "'" + columns[i] + "'" : std::string("no more columns")));
    }
    std::vector<ClaimRow> rows;
    for (std::size_t k = 1; k < records.size(); ++k) {
        const CsvRecord& record = records[k];
        if (record.fields.size() != columns.size())
            throw Error(fmt::format("{}: line {}: {} fields, expected the header's {}", label, record.line,
                                    record.fields.size(), columns.size()));
        rows.push_back(row_of(Fields(record, label)));
    }
    return rows;
}

std::vector<ClaimRow> read_claims_csv(const std::filesystem::path& file) {
    return parse_claims_csv(read_file(file), file.string());
}

}  // namespace ebnn::experiment
