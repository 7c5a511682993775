#pragma once
// What the approximator and the environment checkers share: how a check is
// run and reported, a checker as a table of named checks, and the checks of
// a plugin's metadata and schema.
#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ebnn/conformance.hpp"
#include "ebnn/plugin.hpp"
#include "ebnn/types.hpp"

namespace ebnn {

class PluginRegistry;
struct PluginInfo;

namespace conformance {

/// A check that did not hold: its message is the FAIL line's detail.
struct CheckFailed : std::runtime_error {
    using std::runtime_error::runtime_error;
};

inline void require(bool ok, const std::string& message) {
    if (!ok) throw CheckFailed(message);
}

/// One report line: multi-line messages (schema violations) joined with " | ".
std::string short_error(const std::exception& e);

/// "ConfigError", "NumericalError", ... or the type's name.
std::string exception_kind(const std::exception& e);

/// Runs `body` (which returns the PASS detail); any exception that escapes
/// it is the check's failure, reported with its type and message.
void run_check(ConformanceReport& report, const std::string& name, const std::function<std::string()>& body);

/// One row of a checker's table: a check's name and its body, which takes
/// from `Fixtures` exactly what the check needs (built fresh, or shared
/// read-only) and returns the PASS detail or throws. No check sees what
/// another one did, so any selection of rows, in any order, tests the same.
template <class Fixtures>
struct NamedCheck {
    const char* name;
    std::string (*body)(Fixtures&);
};

/// The names of a table's checks, in its order.
template <class Fixtures>
std::vector<std::string> check_names(const std::vector<NamedCheck<Fixtures>>& table) {
    std::vector<std::string> names;
    for (const auto& check : table) names.emplace_back(check.name);
    return names;
}

/// A ConfigError unless every name in `only` is one of `names`.
void require_known_checks(const std::vector<std::string>& only, const std::vector<std::string>& names,
                          const std::string& kind);

/// true if `only` is empty (every check) or names `name`.
bool selected(const std::vector<std::string>& only, const std::string& name);

/// Runs the rows of `table` that `only` selects (all if empty), in table
/// order, one report line each.
template <class Fixtures>
void run_checks(ConformanceReport& report, const std::vector<NamedCheck<Fixtures>>& table, Fixtures& fixtures,
                const std::vector<std::string>& only) {
    for (const auto& check : table)
        if (selected(only, check.name)) run_check(report, check.name, [&] { return check.body(fixtures); });
}

/// Expect `fn` to throw E; anything else is a failure message.
template <class E, class Fn>
void expect_throw(Fn&& fn, const std::string& what, const char* expected) {
    try {
        fn();
    } catch (const E&) {
        return;
    } catch (const std::exception& e) {
        throw CheckFailed(what + ": threw " + exception_kind(e) + " (" + short_error(e) + "), expected " +
                          expected);
    }
    throw CheckFailed(what + ": accepted, expected " + expected);
}

/// Threads released at once (a latch) that stop at the first failure.
class ThreadRace {
public:
    /// Runs body(t) on threads t = 0..threads-1 and joins them; returns the
    /// first failure (from fail() or an exception escaping a body), or "".
    std::string run(int threads, const std::function<void(int)>& body);
    /// Records `what` if it is the first failure, and stops every thread.
    void fail(const std::string& what);
    /// Bodies loop until this is true (or their own end).
    bool stopped() const { return stop_.load(std::memory_order_relaxed); }

private:
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::string first_;
};

/// Bitwise equal, NaN equal to NaN.
bool identical(ConstMatrixRef a, ConstMatrixRef b);

/// The plugin `name_or_path` as the checks need it: loaded (a missing plugin
/// is a PluginError), of the kind `kind` (else a PluginError that names the
/// kind it is), and the name to create it by: its own name when that name
/// finds this very file on the search path, the path otherwise.
std::string open_plugin(PluginRegistry& registry, const std::string& name_or_path, PluginKind kind,
                        ConformanceReport& report);

/// The plugin under test, as the checks every plugin gets see it.
struct PluginUnderTest {
    PluginRegistry& registry;
    std::string ref;  ///< what open_plugin returned
};

/// The user's params block resolved against the plugin's schema, or null if
/// the plugin's own defaults do not validate (the FAIL line of "defaults
/// validate"). A params block that does not validate is a ConfigError: the
/// user's mistake, not the plugin's.
nlohmann::json resolve_params(const PluginUnderTest& plugin, const nlohmann::json& params);

/// The checks every plugin gets first, before those of its kind.
std::string check_metadata(const PluginUnderTest& plugin);
std::string check_parameter_schema(const PluginUnderTest& plugin);
std::string check_defaults_validate(const PluginUnderTest& plugin);
/// `create` with {"no_such_key": 1} must throw ConfigError.
std::string check_unknown_key_refused(const std::function<void(const nlohmann::json& params)>& create);

/// The rows of those checks, for a checker whose `Fixtures` has
/// `plugin()` (a PluginUnderTest) and `create_with(params)`.
template <class Fixtures>
std::vector<NamedCheck<Fixtures>> plugin_checks() {
    return {
        {"metadata", [](Fixtures& f) { return check_metadata(f.plugin()); }},
        {"parameter schema", [](Fixtures& f) { return check_parameter_schema(f.plugin()); }},
        {"defaults validate", [](Fixtures& f) { return check_defaults_validate(f.plugin()); }},
        {"bad parameters refused",
         [](Fixtures& f) {
             return check_unknown_key_refused([&](const nlohmann::json& params) { f.create_with(params); });
         }},
    };
}

/// `first` followed by `then`.
template <class Fixtures>
std::vector<NamedCheck<Fixtures>> concat(std::vector<NamedCheck<Fixtures>> first,
                                         const std::vector<NamedCheck<Fixtures>>& then) {
    first.insert(first.end(), then.begin(), then.end());
    return first;
}

}  // namespace conformance
}  // namespace ebnn
