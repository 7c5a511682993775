// A plugin that claims a newer API version than the host: must be refused
// with both version numbers in the message.
#include "ebnn/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const ebnn::PluginEntry* ebnn_plugin_entry() {
    static const ebnn::PluginEntry entry{ebnn::kPluginApiVersion + 1, ebnn::abi_fingerprint(),
                                         ebnn::PluginKind::approximator, "future-api", "9.9", "from the future",
                                         "{}", nullptr, nullptr};
    return &entry;
}
