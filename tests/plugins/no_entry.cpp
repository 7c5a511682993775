// A shared library that is not an EBNN plugin (no ebnn_plugin_entry).
extern "C" __attribute__((visibility("default"))) int some_other_symbol() { return 42; }
