// claims.csv read back (`ebnn claims --rows`): CSV fields with the quoting
// the writer produces, the round trip of every kind of row (difference,
// ratio, reference; texts with commas, quotes and line breaks), and each
// refusal naming the file and the line.
#include <algorithm>

#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/claims.hpp"
#include "ebnn/experiment/claims_table.hpp"
#include "ebnn/experiment/csv.hpp"
#include "claims_test_support.hpp"

using namespace ebnn;
using namespace ebnn::experiment;
using Kind = ClaimMeasure::Kind;

namespace {

// Training steps that differ by seed, so that the speed-up is not 1.
RunResult seeded_run(const std::string& variant, std::uint64_t seed, std::vector<double> success) {
    return test::run(variant, seed, std::move(success), 10 + static_cast<int>(seed));
}

// Rows of every comparison: a difference and a reference row (mean
// success), and a ratio (speed-up), with texts that need quoting.
std::vector<ClaimRow> some_rows() {
    const std::vector<RunResult> runs{seeded_run("v, \"quoted\"", 1, {0.1, 0.5, 0.9}), seeded_run("v, \"quoted\"", 2, {0.2, 0.9, 1}),
                                      seeded_run("v, \"quoted\"", 3, {0.3, 0.6, 0.9}), seeded_run("b", 1, {0, 0.2, 0.4}),
                                      seeded_run("b", 2, {0.1, 0.3, 0.9}),            seeded_run("b", 3, {0.0, 0.0, 0.3})};
    BootstrapSettings fast;
    fast.resamples = 500;
    Claim c;
    c.id = "c1";
    c.figure = "Fig. 13";
    c.source = "Thrun 1995, Fig. 13";
    c.claim = "a claim with a comma, a \"quote\"\nand a line break";
    c.run = "r";
    c.variants = {"v, \"quoted\""};
    c.baselines = {"b"};
    c.reference = 0.4;
    c.margin = 0.05;
    Claim s = c;
    s.id = "c2";
    s.reference.reset();
    s.measure.kind = Kind::speedup;
    s.measure.levels = {0.2, 0.5};
    auto rows = evaluate_claim(c, runs, "runs/r", fast);
    for (auto& r : evaluate_claim(s, runs, "runs/r", fast)) rows.push_back(r);
    return rows;
}

std::string csv_refusal(const std::string& text) {
    try {
        parse_claims_csv(text, "rows.csv");
    } catch (const Error& e) {
        return e.what();
    }
    FAIL("accepted: " << text);
    return {};
}

std::string header() {
    std::string out;
    for (const auto& c : claims_csv_columns()) out += (out.empty() ? "" : ",") + c;
    return out + "\n";
}

// The CSV of some_rows() with one field of its first row replaced.
std::string with_field(const std::string& column, const std::string& value) {
    const auto& columns = claims_csv_columns();
    const std::size_t k = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), column) - columns.begin());
    auto records = read_csv_records(claims_csv(some_rows()), "x");
    records.at(1).fields.at(k) = value;
    std::string line;
    for (const auto& f : records[1].fields) line += (line.empty() ? "" : ",") + csv_field(f);
    return header() + line + "\n";
}

}  // namespace

TEST_CASE("csv: fields are quoted only when needed and read back") {
    CHECK(csv_field("plain") == "plain");
    CHECK(csv_field("a,b") == "\"a,b\"");
    CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
    CHECK(csv_field("two\nlines") == "\"two\nlines\"");
    const std::string text = "a," + csv_field("b,\"c\"") + ",\n\r\n" + csv_field("x\ny") + ",\"\",z\r\n";
    const auto records = read_csv_records(text, "t.csv");
    REQUIRE(records.size() == 2);  // the blank line is skipped
    CHECK(records[0].line == 1);
    CHECK(records[0].fields == std::vector<std::string>{"a", "b,\"c\"", ""});
    CHECK(records[1].line == 3);
    CHECK(records[1].fields == std::vector<std::string>{"x\ny", "", "z"});
    CHECK_THROWS_WITH(read_csv_records("a,b\nc,d\"e\n", "t.csv"),
                      Catch::Contains("t.csv: line 2: a quote inside an unquoted field"));
    CHECK_THROWS_WITH(read_csv_records("a\n\"b\"c\n", "t.csv"),
                      Catch::Contains("t.csv: line 2: text after a quoted field's closing quote"));
    CHECK_THROWS_WITH(read_csv_records("a\n\"b\n\nc\n", "t.csv"),
                      Catch::Contains("t.csv: line 2: a quoted field is not closed"));
}

TEST_CASE("claims csv: rows written and read back are the same rows") {
    const auto rows = some_rows();
    REQUIRE(rows.size() == 3);  // difference, reference, ratio
    const std::string csv = claims_csv(rows);
    const auto back = parse_claims_csv(csv, "claims.csv");
    REQUIRE(back.size() == rows.size());
    CHECK(claims_csv(back) == csv);
    CHECK(claims_markdown(back) == claims_markdown(rows));
    CHECK(claims_text(back) == claims_text(rows));
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto &a = rows[i], &b = back[i];
        CHECK(b.claim.claim == a.claim.claim);
        CHECK(b.claim.measure == a.claim.measure);
        CHECK(b.claim.expect == a.claim.expect);
        CHECK(b.variant == a.variant);
        CHECK(b.baseline == a.baseline);
        CHECK(b.against_reference == a.against_reference);
        CHECK(b.ratio == a.ratio);
        CHECK(b.variant_value.ci.hi == a.variant_value.ci.hi);  // full precision, exactly
        CHECK(b.variant_reached == a.variant_reached);
        CHECK(b.comparison.value == a.comparison.value);
        CHECK(b.null_value == a.null_value);
        CHECK(b.test.has_value() == a.test.has_value());
        if (a.test) CHECK(b.test->p_value == a.test->p_value);
        CHECK(b.verdict == a.verdict);
    }
    CHECK(back[1].against_reference);
    CHECK(back[2].ratio);
    CHECK(back[2].variant_reached.has_value());
    CHECK_FALSE(back[2].test);
    CHECK(parse_claims_csv(header(), "empty.csv").empty());  // a header alone: no rows
}

TEST_CASE("claims csv: what is not claims.csv is refused naming the file and the line") {
    CHECK_THAT(csv_refusal(""), Catch::Contains("rows.csv: empty"));
    // The cup example's former 17 columns.
    CHECK_THAT(csv_refusal("id,figure,source,claim,variant,measure,baseline,value\n"),
               Catch::Contains("rows.csv: line 1: not the claims.csv header") &&
                   Catch::Contains("column 1 is 'id', expected 'claim_id'"));
    std::string short_header = header();
    short_header.erase(short_header.rfind(','));
    CHECK_THAT(csv_refusal(short_header + "\n"), Catch::Contains("column 29 is missing, expected 'verdict'"));
    CHECK_THAT(csv_refusal(header() + "a,b,c\n"), Catch::Contains("rows.csv: line 2: 3 fields, expected the header's 29"));
    // Line numbers count the line breaks inside quoted fields.
    const std::string csv = claims_csv(some_rows());
    CHECK_THAT(csv_refusal(csv + "a,b\n"), Catch::Contains("rows.csv: line 8: 2 fields"));

    CHECK_THAT(csv_refusal(with_field("variant_mean", "0.5x")),
               Catch::Contains("rows.csv: line 2: column 'variant_mean': '0.5x' is not a number"));
    CHECK_THAT(csv_refusal(with_field("estimate_ci95_lo", "")), Catch::Contains("column 'estimate_ci95_lo': '' is not a number"));
    CHECK_THAT(csv_refusal(with_field("pairs", "2.5")), Catch::Contains("column 'pairs': '2.5' is not a count"));
    CHECK_THAT(csv_refusal(with_field("variant_runs", "-1")), Catch::Contains("column 'variant_runs'"));
    CHECK_THAT(csv_refusal(with_field("verdict", "holds mostly")),
               Catch::Contains("line 2: column 'verdict': 'holds mostly' is not a verdict"));
    CHECK_THAT(csv_refusal(with_field("expect", "bigger")), Catch::Contains("column 'expect': 'bigger' is not an expectation"));
    CHECK_THAT(csv_refusal(with_field("comparison", "sum")), Catch::Contains("column 'comparison': 'sum' is not a comparison"));
    CHECK_THAT(csv_refusal(with_field("wilcoxon_method", "exactly")), Catch::Contains("is not a Wilcoxon method"));
    CHECK_THAT(csv_refusal(with_field("wilcoxon_method", "")), Catch::Contains("column 'wilcoxon_p'") &&
                                                               Catch::Contains("both empty or both set"));
    CHECK_THAT(csv_refusal(header() + "x,\"unclosed\n"), Catch::Contains("rows.csv: line 2: a quoted field is not closed"));
}
