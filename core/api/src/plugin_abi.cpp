#include <string>

#include "ebnn/plugin.hpp"

namespace ebnn {

namespace {

std::string version_text(std::uint32_t v, std::uint32_t base) {
    return std::to_string(v / (base * base)) + "." + std::to_string(v / base % base) + "." + std::to_string(v % base);
}

}  // namespace

std::string abi_differences(const AbiFingerprint& plugin, const AbiFingerprint& host) {
    std::string text;
    const auto compare = [&](const char* what, std::uint32_t p, std::uint32_t h, std::string shown_p = "",
                             std::string shown_h = "") {
        if (p == h) return;
        if (shown_p.empty()) shown_p = std::to_string(p), shown_h = std::to_string(h);
        text += std::string("\n    ") + what + ": plugin " + shown_p + ", host " + shown_h;
    };
    compare("sizeof(PluginEntry)", plugin.entry_size, host.entry_size);
    compare("alignof(PluginEntry)", plugin.entry_align, host.entry_align);
    compare("sizeof(ApproximatorSpec)", plugin.spec_size, host.spec_size);
    compare("alignof(ApproximatorSpec)", plugin.spec_align, host.spec_align);
    compare("sizeof(nlohmann::json)", plugin.json_size, host.json_size);
    compare("sizeof(std::string)", plugin.string_size, host.string_size);
    compare("sizeof(ebnn::Vector)", plugin.vector_size, host.vector_size);
    compare("sizeof(ebnn::Matrix)", plugin.matrix_size, host.matrix_size);
    compare("sizeof(ebnn::StepResult)", plugin.step_result_size, host.step_result_size);
    compare("sizeof(ebnn::Index)", plugin.index_size, host.index_size);
    compare("Eigen version", plugin.eigen_version, host.eigen_version, version_text(plugin.eigen_version, 100),
            version_text(host.eigen_version, 100));
    compare("EIGEN_MAX_ALIGN_BYTES", plugin.eigen_max_align_bytes, host.eigen_max_align_bytes);
    compare("nlohmann_json version", plugin.nlohmann_json_version, host.nlohmann_json_version,
            version_text(plugin.nlohmann_json_version, 100), version_text(host.nlohmann_json_version, 100));
    compare("C++ ABI (__GXX_ABI_VERSION)", plugin.cxx_abi_version, host.cxx_abi_version);
    compare("_GLIBCXX_USE_CXX11_ABI", plugin.cxx11_string_abi, host.cxx11_string_abi);
    return text;
}

}  // namespace ebnn
