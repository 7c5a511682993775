// examples/cup configs against examples/cup/cup.schema.json.
#include <catch2/catch.hpp>

#include "cup/config.hpp"
#include "cup_test_support.hpp"
#include "ebnn/error.hpp"

using namespace ebnn::cup;
using Catch::Matchers::Contains;

TEST_CASE("the shipped configs validate and resolve their paths") {
    for (const char* file : {"cup.json", "cup-quick.json"}) {
        const auto c = load_config(std::string(EBNN_CUP_SOURCE_DIR "/") + file);
        CHECK(c.rules == std::filesystem::path(EBNN_CUP_SOURCE_DIR) / "cup.rules");
        CHECK(c.faulty_rules.size() == 2);
        // cup.json adds four scenarios with networks trained from the faulty rule files.
        CHECK(c.scenarios.size() == (file == std::string("cup.json") ? 7u : 3u));
        CHECK(c.domain_theory.network.approximator == "mlp");
        CHECK(c.resolved.at("ebl").at("rules") == c.rules.string());
    }
}

TEST_CASE("defaults come from the schema") {
    const auto c = test::parse(nlohmann::json::object());
    CHECK(c.seed == 1);
    CHECK(c.n_values == std::vector<std::size_t>{2, 4, 6, 8, 12, 16, 24, 32});
    CHECK(c.positive_fraction == 0.5);
    CHECK(c.domain_theory.positive_fraction == 0.5);
    CHECK(c.target_net.approximator == "mlp");
    CHECK(c.target_net.params == nlohmann::json::object());
    REQUIRE(c.scenarios.size() == 3);
    CHECK(c.scenarios[0].arbitration.policy == ebnn::ArbitrationSettings::Policy::lob_star);
    CHECK(c.resolved.at("experiment").at("repeats") == c.repeats);
    CHECK(c.first_repeat == 1);
}

TEST_CASE("the shipped experiment reports 30 repeats never used for a choice (the protocol's 31-60)") {
    const auto c = load_config(EBNN_CUP_SOURCE_DIR "/cup.json");
    CHECK(c.repeats >= 30);
    CHECK(c.first_repeat == 31);
    auto j = test::small_config();
    j["experiment"]["first_repeat"] = 0;
    CHECK_THROWS_WITH(test::parse(j), Contains("/experiment/first_repeat"));
}

TEST_CASE("unknown keys and bad values are refused with their JSON path") {
    auto j = test::small_config();
    j["experiment"]["repeat"] = 3;
    CHECK_THROWS_AS(test::parse(j), ebnn::ConfigError);
    CHECK_THROWS_WITH(test::parse(j), Contains("test config") && Contains("/experiment"));

    j = test::small_config();
    j["experiment"]["scenarios"][0]["theory"] = "medium";
    CHECK_THROWS_WITH(test::parse(j), Contains("/experiment/scenarios/0/theory"));

    j = test::small_config();
    j["experiment"]["scenarios"][1]["arbitration"] = {{"policy", "lob*"}};  // no delta_max
    CHECK_THROWS_WITH(test::parse(j), Contains("/experiment/scenarios/1/arbitration") && Contains("delta_max"));

    j = test::small_config();
    j["experiment"]["scenarios"][1]["name"] = "strong-lob";
    CHECK_THROWS_WITH(test::parse(j), Contains("used twice"));

    j = test::small_config();
    j["data"]["positive_fraction"] = 1.5;
    CHECK_THROWS_WITH(test::parse(j), Contains("/data/positive_fraction"));
}

TEST_CASE("counts have maxima the code can hold, so none wraps around") {
    // 4294967297 = 2^32 + 1 used to become 1 repeat in an int.
    const std::vector<std::pair<nlohmann::json::json_pointer, std::uint64_t>> too_large{
        {nlohmann::json::json_pointer("/ebl/check_objects"), 1000001},
        {nlohmann::json::json_pointer("/experiment/repeats"), 4294967297},
        {nlohmann::json::json_pointer("/data/test_examples"), 1000001},
        {nlohmann::json::json_pointer("/domain_theory/strong_examples"), 1000001},
        {nlohmann::json::json_pointer("/domain_theory/weak_examples"), 1000001},
        {nlohmann::json::json_pointer("/experiment/n_values/0"), 1000001},
    };
    for (const auto& [pointer, value] : too_large) {
        INFO(pointer.to_string());
        auto j = test::small_config();
        j[pointer] = value;
        CHECK_THROWS_WITH(test::parse(j), Contains(pointer.to_string()));
        j[pointer] = 1;
        CHECK_NOTHROW(test::parse(j));
    }
}

TEST_CASE("a scenario's arbitration block becomes typed settings, errors naming the block and key") {
    using ebnn::cup::read_arbitration;
    using Policy = ebnn::ArbitrationSettings::Policy;
    const auto lob = read_arbitration({{"policy", "lob*"}, {"delta_max", 0.2}}, "cup.json: /arbitration");
    CHECK(lob.policy == Policy::lob_star);
    CHECK(ebnn::make_arbitration(lob)->alpha(0.1) == Approx(0.5));
    CHECK(ebnn::make_arbitration(lob)->describe() == "LOB*(delta_max=0.2)");
    const auto fixed = read_arbitration({{"policy", "static"}, {"alpha", 1.0}}, "x");
    CHECK(ebnn::make_arbitration(fixed)->alpha(9.0) == Approx(1.0));
    CHECK(ebnn::make_arbitration(read_arbitration({{"policy", "induction"}}, "x"))->alpha(0.0) == 0.0);

    CHECK_THROWS_WITH(read_arbitration({{"policy", "lob*"}}, "cup.json: /arbitration"),
                      Contains("cup.json: /arbitration") && Contains("/delta_max"));
    CHECK_THROWS_WITH(read_arbitration({{"policy", "magic"}}, "x"), Contains("magic"));
    CHECK_THROWS_AS(read_arbitration({{"policy", "static"}, {"alpha", -2.0}}, "x"), ebnn::ConfigError);
}
