#include "ebnn/experiment/claims_file.hpp"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "ebnn/error.hpp"
#include "ebnn/experiment/config.hpp"
#include "ebnn/json_schema.hpp"

namespace ebnn::experiment {

namespace {

using nlohmann::json;

const json& claims_schema() {
    static const json schema = load_shipped_schema("claims.schema.json");
    return schema;
}

ClaimMeasure::Kind kind_of(const std::string& name) {
    using K = ClaimMeasure::Kind;
    static const std::map<std::string, K> kinds{
        {"mean_test_success", K::mean_test_success}, {"final_test_success", K::final_test_success},
        {"episodes_to_level", K::episodes_to_level}, {"examples_to_level", K::examples_to_level},
        {"speedup", K::speedup},                     {"condition_success", K::condition_success},
        {"domain_theory_rms", K::domain_theory_rms}};
    return kinds.at(name);  // the schema allows no other
}

ClaimExpectation expectation_of(const std::string& name) {
    using E = ClaimExpectation;
    static const std::map<std::string, E> kinds{
        {"greater", E::greater}, {"less", E::less}, {"equal", E::equal}, {"not_less", E::not_less},
        {"not_greater", E::not_greater}};
    return kinds.at(name);
}

ClaimMeasure measure_of(const json& m) {
    ClaimMeasure out;
    out.kind = kind_of(m["name"].get<std::string>());
    if (m.contains("level")) out.level = m["level"].get<double>();
    if (m.contains("window")) out.window = m["window"].get<int>();
    if (m.contains("levels")) out.levels = m["levels"].get<std::vector<double>>();
    if (m.contains("condition")) out.condition = m["condition"].get<std::string>();
    if (m.value("unreached", "count") == "exclude") out.unreached = ClaimMeasure::Unreached::exclude;
    return out;
}

Claim claim_of(const json& c, const std::string& at) {
    Claim out;
    out.at = at;
    out.id = c["id"].get<std::string>();
    out.figure = c["figure"].get<std::string>();
    out.source = c["source"].get<std::string>();
    out.claim = c["claim"].get<std::string>();
    out.run = c["run"].get<std::string>();
    if (c.contains("baseline_run")) out.baseline_run = c["baseline_run"].get<std::string>();
    out.variants = c["variants"].get<std::vector<std::string>>();
    if (c.contains("baselines")) out.baselines = c["baselines"].get<std::vector<std::string>>();
    if (c.contains("reference")) out.reference = c["reference"].get<double>();
    out.measure = measure_of(c["measure"]);
    out.expect = expectation_of(c["expect"].get<std::string>());
    if (c.contains("margin")) out.margin = c["margin"].get<double>();
    // What the schema cannot say. From another run folder a baseline may
    // share a variant's name: they are different runs.
    const bool same_folder = out.baseline_run.empty() || out.baseline_run == out.run;
    for (std::size_t j = 0; same_folder && j < out.baselines.size(); ++j)
        if (std::find(out.variants.begin(), out.variants.end(), out.baselines[j]) != out.variants.end())
            throw ConfigError(fmt::format("{}/baselines/{}: '{}' is also one of the variants; a variant is not "
                                          "compared with itself",
                                          at, j, out.baselines[j]));
    if (is_ratio(out.measure) && out.baselines.empty())
        throw ConfigError(at + "/baselines: measure 'speedup' is a ratio of a variant to a baseline: expected at "
                               "least one baseline");
    if (out.reference && is_ratio(out.measure) && !(*out.reference > 0))
        throw ConfigError(at + "/reference: a speed-up to compare with must be positive");
    return out;
}

}  // namespace

std::vector<Claim> parse_claims(const json& document, const std::string& label) {
    validate_json(document, claims_schema(), label);
    std::vector<Claim> claims;
    const json& list = document["claims"];
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string at = fmt::format("{}: /claims/{}", label, i);
        claims.push_back(claim_of(list[i], at));
        for (std::size_t k = 0; k + 1 < claims.size(); ++k)
            if (claims[k].id == claims.back().id)
                throw ConfigError(fmt::format("{}/id: claim id '{}' is used twice (also /claims/{})", at,
                                              claims.back().id, k));
    }
    return claims;
}

std::vector<Claim> read_claims(const std::filesystem::path& file) {
    return parse_claims(load_json_file(file), file.string());
}

}  // namespace ebnn::experiment
