#pragma once
// The entry of one variant in a summary (summary.json's "variants"), by name.
#include <string>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace ebnn::test {

inline const nlohmann::json& summary_entry(const nlohmann::json& summary, const std::string& name) {
    for (const auto& v : summary["variants"])
        if (v["name"] == name) return v;
    FAIL("no variant " << name);
    static const nlohmann::json none;
    return none;
}

}  // namespace ebnn::test
