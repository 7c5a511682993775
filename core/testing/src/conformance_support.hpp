#pragma once
// What the approximator and the environment checkers share: how a check is
// run and reported, and the checks of a plugin's metadata and schema.
#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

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

/// The checks every plugin gets first ("metadata" ... "bad parameters
/// refused"), followed by those of its kind.
std::vector<std::string> after_plugin_checks(const std::vector<std::string>& kind_checks);

/// Bitwise equal, NaN equal to NaN.
bool identical(ConstMatrixRef a, ConstMatrixRef b);

/// The plugin `name_or_path` as the checks need it: loaded (a missing plugin
/// is a PluginError), of the kind `kind` (else a PluginError that names the
/// kind it is), and the name to create it by: its own name when that name
/// finds this very file on the search path, the path otherwise.
std::string open_plugin(PluginRegistry& registry, const std::string& name_or_path, PluginKind kind,
                        ConformanceReport& report);

/// The checks "metadata", "parameter schema" and "defaults validate"; then
/// the user's params block resolved (a ConfigError if it does not validate:
/// the user's mistake, not the plugin's). Returns the resolved params, or
/// null if the plugin's own defaults do not validate.
nlohmann::json check_metadata_and_schema(PluginRegistry& registry, const std::string& ref,
                                         const nlohmann::json& params, ConformanceReport& report);

/// The check "bad parameters refused": `create` with {"no_such_key": 1}
/// must throw ConfigError.
void check_unknown_key_refused(ConformanceReport& report,
                               const std::function<void(const nlohmann::json& params)>& create);

}  // namespace conformance
}  // namespace ebnn
