# Plugins that exist only to test the registry: a well-formed toy
# approximator, one built for another API version, one built with another ABI
# (EIGEN_MAX_ALIGN_BYTES), one of an unknown kind, a library without an entry
# point, an environment (for wrong-kind errors), and one that throws on request. They go to their own
# folder so `ebnn plugins` never shows them.
set(EBNN_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-plugins")
ebnn_add_plugin(NAME toy-linear SOURCES toy_linear.cpp NO_INSTALL)
ebnn_add_plugin(NAME future-api SOURCES future_api.cpp NO_INSTALL)
ebnn_add_plugin(NAME no-entry SOURCES no_entry.cpp NO_INSTALL)
ebnn_add_plugin(NAME toy-env SOURCES toy_env.cpp NO_INSTALL)
ebnn_add_plugin(NAME abi-mismatch SOURCES abi_mismatch.cpp NO_INSTALL)
target_compile_definitions(ebnn-abi-mismatch PRIVATE EIGEN_MAX_ALIGN_BYTES=64)
ebnn_add_plugin(NAME bad-kind SOURCES bad_kind.cpp NO_INSTALL)
ebnn_add_plugin(NAME throwing SOURCES throwing.cpp NO_INSTALL)
add_custom_target(ebnn_test_plugins DEPENDS ebnn-toy-linear ebnn-future-api ebnn-no-entry ebnn-toy-env
                                            ebnn-abi-mismatch ebnn-bad-kind ebnn-throwing)
