// CLAIMS.json for `ebnn claims`: what schemas/claims.schema.json and the
// reader refuse, each error naming the file and the JSON path.
#include <catch2/catch.hpp>

#include "ebnn/error.hpp"
#include "ebnn/experiment/claims_file.hpp"

using namespace ebnn;
using namespace ebnn::experiment;
using nlohmann::json;

namespace {

json one_claim() {
    return {{"id", "fig13-faster"},
            {"figure", "Fig. 13"},
            {"source", "Thrun 1995, Fig. 13"},
            {"claim", "EBNN learns faster"},
            {"run", "fig13"},
            {"variants", {"EBNN (LOB*)"}},
            {"baselines", {"induction", "induction (tuned)"}},
            {"measure", {{"name", "episodes_to_level"}, {"level", 0.8}}},
            {"expect", "less"},
            {"margin", 5}};
}

json document(json claim) { return {{"claims", json::array({std::move(claim)})}}; }

// The message of the ConfigError that parsing `doc` throws.
std::string refusal(const json& doc) {
    try {
        parse_claims(doc, "claims.json");
    } catch (const ConfigError& e) {
        return e.what();
    }
    FAIL("accepted: " << doc.dump());
    return {};
}

}  // namespace

TEST_CASE("claims file: a valid claim is read with its defaults") {
    const auto claims = parse_claims(document(one_claim()), "claims.json");
    REQUIRE(claims.size() == 1);
    const Claim& c = claims[0];
    CHECK(c.id == "fig13-faster");
    CHECK(c.baselines == std::vector<std::string>{"induction", "induction (tuned)"});
    CHECK(c.measure.kind == ClaimMeasure::Kind::episodes_to_level);
    CHECK(c.measure.level == 0.8);
    CHECK(c.measure.window == 3);
    CHECK(c.expect == ClaimExpectation::less);
    CHECK(c.margin == 5);
    CHECK(c.at == "claims.json: /claims/0");
    CHECK_FALSE(c.reference);

    auto speed = one_claim();
    speed["measure"] = {{"name", "speedup"}};
    speed.erase("margin");
    const auto s = parse_claims(document(speed), "claims.json").at(0);
    CHECK(s.measure.levels == std::vector<double>{0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8});
    CHECK(s.margin == 0.05);
}

TEST_CASE("claims file: schema errors name the file and the JSON path") {
    auto c = one_claim();
    c.erase("expect");
    auto msg = refusal(document(c));
    CHECK_THAT(msg, Catch::Contains("claims.json") && Catch::Contains("/claims/0") && Catch::Contains("expect"));

    c = one_claim();
    c["expect"] = "bigger";
    CHECK_THAT(refusal(document(c)), Catch::Contains("claims.json") && Catch::Contains("/claims/0/expect"));

    c = one_claim();
    c["measure"] = {{"name", "episodes_to_level"}};  // no level
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/measure"));

    c = one_claim();
    c["measure"] = {{"name", "mean_test_success"}, {"level", 0.5}};  // a level means nothing here
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/measure"));

    c = one_claim();
    c["measure"] = {{"name", "examples_to_level"}, {"level", 1.5}};
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/measure/level"));

    c = one_claim();
    c["measure"] = {{"name", "condition_success"}};
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/measure"));

    c = one_claim();
    c["variants"] = json::array();
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/variants"));

    c = one_claim();
    c["margin"] = -1;
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/margin"));

    c = one_claim();
    c["colour"] = "red";
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0"));

    c = one_claim();
    c.erase("baselines");  // neither baselines nor a reference
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0"));

    c = one_claim();
    c["run"] = "../elsewhere";
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/run"));

    CHECK_THAT(refusal({{"claims", json::array()}}), Catch::Contains("claims.json") && Catch::Contains("/claims"));
}

TEST_CASE("claims file: what the schema cannot say") {
    auto second = one_claim();
    second["variants"] = {"EBNN n=5"};
    CHECK_THAT(refusal({{"claims", {one_claim(), second}}}),
               Catch::Contains("claims.json: /claims/1/id") && Catch::Contains("'fig13-faster' is used twice"));

    auto c = one_claim();
    c["baselines"] = {"induction", "EBNN (LOB*)"};
    CHECK_THAT(refusal(document(c)), Catch::Contains("claims.json: /claims/0/baselines/1") &&
                                         Catch::Contains("also one of the variants"));

    c = one_claim();
    c.erase("baselines");
    c["reference"] = 3.4;
    c["measure"] = {{"name", "speedup"}};
    CHECK_THAT(refusal(document(c)), Catch::Contains("claims.json: /claims/0/baselines"));

    c = one_claim();
    c["reference"] = 0;
    c["measure"] = {{"name", "speedup"}};
    CHECK_THAT(refusal(document(c)), Catch::Contains("claims.json: /claims/0/reference"));

    // A reference alone is enough for the other measures.
    c = one_claim();
    c.erase("baselines");
    c["reference"] = 19;
    CHECK(parse_claims(document(c), "claims.json").at(0).reference == 19);
}

TEST_CASE("claims file: baselines from another run folder") {
    // Fig. 17's static alpha against Fig. 15's LOB*: the same variant name
    // in two folders is two sets of runs, so it may be its own baseline.
    auto c = one_claim();
    c["run"] = "fig17";
    c["baseline_run"] = "fig15";
    c["variants"] = {"EBNN n=8192"};
    c["baselines"] = {"EBNN n=8192"};
    const Claim read = parse_claims(document(c), "claims.json").at(0);
    CHECK(read.run == "fig17");
    CHECK(read.baseline_run == "fig15");
    CHECK(parse_claims(document(one_claim()), "claims.json").at(0).baseline_run.empty());

    c["baseline_run"] = "fig17";  // the same folder: a variant is not its own baseline
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/baselines/0") && Catch::Contains("also one of"));

    c["baseline_run"] = "../fig15";
    CHECK_THAT(refusal(document(c)), Catch::Contains("/claims/0/baseline_run"));

    c = one_claim();
    c.erase("baselines");
    c["reference"] = 19;
    c["baseline_run"] = "fig15";  // no baselines to read from it
    CHECK_THAT(refusal(document(c)), Catch::Contains("claims.json") && Catch::Contains("/claims/0"));
}

TEST_CASE("claims file: the shipped paper claims are valid") {
    const auto claims = read_claims(std::string(EBNN_SOURCE_DIR) + "/examples/paper/claims.json");
    CHECK(claims.size() >= 10);
}
