#pragma once
// What every fuzz target shares: a scratch folder of its own (removed at
// exit), the plugin registry of the build tree (the real plugins), and the
// rule the targets check: hostile input may only ever end in an ebnn::Error.
// Any other exception (a nlohmann type_error, std::bad_alloc, ...) would
// reach the user as "internal error" (exit 3), so it aborts the fuzzer with
// its type and message; crashes, leaks, UB and hangs are caught by the
// sanitizers and by libFuzzer itself.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace ebnn {
class PluginRegistry;
}

namespace ebnn::fuzz {

/// The process's scratch folder (created on first use).
const std::filesystem::path& scratch_dir();

/// Writes `bytes` to scratch_dir()/name and returns its path.
std::filesystem::path write_scratch(const std::string& name, std::string_view bytes);

/// One registry for the process; it finds the build tree's plugins.
PluginRegistry& registry();

/// The fuzzer's input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// Runs `f`; an ebnn::Error is the expected refusal, anything else aborts.
template <class F>
void expect_only_ebnn_errors(F&& f);

[[noreturn]] void abort_on_foreign_exception(const char* what_kind, const char* what);

}  // namespace ebnn::fuzz

#include "ebnn/error.hpp"

#include <exception>
#include <typeinfo>

template <class F>
void ebnn::fuzz::expect_only_ebnn_errors(F&& f) {
    try {
        f();
    } catch (const ebnn::Error&) {
        // A clear refusal: what hostile input should get.
    } catch (const std::exception& e) {
        abort_on_foreign_exception(typeid(e).name(), e.what());
    } catch (...) {
        abort_on_foreign_exception("a non-std::exception", "");
    }
}
