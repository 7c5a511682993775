// A plugin entry whose kind is neither approximator nor environment.
#include "ebnn/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const ebnn::PluginEntry* ebnn_plugin_entry() {
    static const ebnn::PluginEntry entry{ebnn::kPluginApiVersion, ebnn::abi_fingerprint(),
                                         static_cast<ebnn::PluginKind>(7), "bad-kind", "1.0", "kind 7",
                                         "{}", nullptr, nullptr};
    return &entry;
}
