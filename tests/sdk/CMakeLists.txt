# The plugin SDK: the conformance checker on deliberately broken and on the
# shipped plugins (Catch2), and the install -> out-of-tree build -> check
# round trip (a script).

# Test-only plugins go to test-plugins/, never into an install.
set(EBNN_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/test-plugins")
ebnn_add_plugin(NAME sdk-faulty SOURCES faulty/faulty_plugin.cpp SCHEMA faulty/faulty.schema.json NO_INSTALL)
target_compile_definitions(ebnn-sdk-faulty PRIVATE SDK_TEST_PLUGIN_NAME="sdk-faulty")
ebnn_add_plugin(NAME sdk-loose SOURCES faulty/faulty_plugin.cpp SCHEMA faulty/loose.schema.json NO_INSTALL)
target_compile_definitions(ebnn-sdk-loose PRIVATE SDK_TEST_PLUGIN_NAME="sdk-loose")
# The environment checker's counterparts: a corridor with switchable defects,
# the same with a loose schema, and with a default its schema refuses.
foreach(variant "faulty-env:faulty_env" "loose-env:faulty_env_loose" "bad-default-env:faulty_env_bad_default")
  string(REPLACE ":" ";" parts "${variant}")
  list(GET parts 0 name)
  list(GET parts 1 schema)
  ebnn_add_plugin(NAME sdk-${name} SOURCES faulty/faulty_env_plugin.cpp SCHEMA faulty/${schema}.schema.json NO_INSTALL)
  target_compile_definitions(ebnn-sdk-${name} PRIVATE SDK_TEST_PLUGIN_NAME="sdk-${name}")
endforeach()
add_custom_target(ebnn_sdk_test_plugins
  DEPENDS ebnn-sdk-faulty ebnn-sdk-loose ebnn-sdk-faulty-env ebnn-sdk-loose-env ebnn-sdk-bad-default-env)

# ebnn::heap_counter_hook: this executable counts its heap allocations, as
# `ebnn` does, so the allocation check measures here too.
ebnn_add_test(NAME test_sdk SOURCES conformance_test.cpp environment_conformance_test.cpp check_independence_test.cpp
              LIBS ebnn::heap_counter_hook)
add_dependencies(test_sdk ebnn_sdk_test_plugins)
# The shipped approximators and environments are checked too; build them first when present.
ebnn_test_uses_plugins(test_sdk EBNN_SDK_SHIPPED_APPROXIMATORS mlp nearest)
ebnn_test_uses_plugins(test_sdk EBNN_SDK_SHIPPED_ENVIRONMENTS simworld xavier)
# The hostile-input cases (tests/hostile, configured before this folder) run
# `ebnn check-plugin` and `ebnn run` on these plugins.
if(TARGET test_hostile)
  add_dependencies(test_hostile ebnn_sdk_test_plugins)
endif()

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
