#pragma once
// "make(params) is refused with a ConfigError whose message names `path`":
// the check every plugin's bad-parameter test makes.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "ebnn/error.hpp"

namespace ebnn::test {

template <class Make>
void check_refused(Make&& make, const nlohmann::json& params, const std::string& path) {
    INFO(params.dump());
    try {
        make(params);
        FAIL("accepted");
    } catch (const ebnn::ConfigError& e) {
        CHECK_THAT(e.what(), Catch::Matchers::Contains(path));
    }
}

}  // namespace ebnn::test
