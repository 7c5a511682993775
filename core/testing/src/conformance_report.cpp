#include <stdexcept>

#include <fmt/format.h>

#include "ebnn/conformance.hpp"

namespace ebnn {

bool ConformanceReport::passed() const { return !checks.empty() && failures() == 0; }

int ConformanceReport::failures() const {
    int n = 0;
    for (const auto& c : checks) n += c.passed ? 0 : 1;
    return n;
}

const CheckResult& ConformanceReport::at(const std::string& name) const {
    for (const auto& c : checks)
        if (c.name == name) return c;
    throw std::out_of_range("conformance check '" + name + "' was not run");
}

std::string ConformanceReport::format() const {
    std::string text = fmt::format("check-plugin: {} {} from {}\n",
                                   resolved_name.empty() ? plugin : resolved_name, version,
                                   file.empty() ? "(not loaded)" : file);
    for (const auto& c : checks)
        text += fmt::format("  {}  {:<34} {}\n", c.passed ? "PASS" : "FAIL", c.name, c.detail);
    const int failed = failures();
    text += fmt::format("{} checks: {} passed, {} failed -> {}\n", checks.size(),
                        static_cast<int>(checks.size()) - failed, failed,
                        passed() ? "CONFORMS" : "DOES NOT CONFORM");
    return text;
}

}  // namespace ebnn
