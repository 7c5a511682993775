# The plugin SDK: the conformance checker on deliberately broken and on the
# shipped plugins (Catch2), and the install -> out-of-tree build -> check
# round trip (a script).

# Test-only plugins go to test-plugins/, never into an install.
set(EBNN_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-plugins")
ebnn_add_plugin(NAME sdk-faulty SOURCES faulty/faulty_plugin.cpp SCHEMA faulty/faulty.schema.json NO_INSTALL)
target_compile_definitions(ebnn-sdk-faulty PRIVATE SDK_TEST_PLUGIN_NAME="sdk-faulty")
ebnn_add_plugin(NAME sdk-loose SOURCES faulty/faulty_plugin.cpp SCHEMA faulty/loose.schema.json NO_INSTALL)
target_compile_definitions(ebnn-sdk-loose PRIVATE SDK_TEST_PLUGIN_NAME="sdk-loose")

ebnn_add_test(NAME test_sdk SOURCES conformance_test.cpp)
add_dependencies(test_sdk ebnn-sdk-faulty ebnn-sdk-loose)
# The shipped approximators are checked too; build them first when present.
ebnn_test_uses_plugins(test_sdk EBNN_SDK_SHIPPED_APPROXIMATORS mlp nearest)

# Installs this build into a temporary prefix, builds examples/rbf-plugin
# against it and runs the installed `ebnn check-plugin` (and `ebnn run`).
# Needs the whole build (every install rule's file), which CTest runs after.
add_test(NAME "test_sdk: install, build rbf example, check-plugin"
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/install_and_build.sh"
          "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}" "${CMAKE_COMMAND}" "${CMAKE_MAKE_PROGRAM}")
set_tests_properties("test_sdk: install, build rbf example, check-plugin" PROPERTIES
  ENVIRONMENT "EBNN_PLUGIN_PATH=;EBNN_SCHEMA_DIR="
  TIMEOUT 600
  LABELS "sdk;install")
