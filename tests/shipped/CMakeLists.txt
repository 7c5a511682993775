# Checks that hold for every plugin the project ships, whatever it is.
ebnn_add_test(NAME test_shipped SOURCES shipped_plugins_test.cpp)
ebnn_test_uses_plugins(test_shipped EBNN_SHIPPED_PLUGINS mlp nearest simworld xavier)
target_compile_definitions(test_shipped PRIVATE EBNN_PROJECT_VERSION="${PROJECT_VERSION}")

# The command line as a user meets it.
add_test(NAME "cli: --version" COMMAND ebnn --version)
set_tests_properties("cli: --version" PROPERTIES PASS_REGULAR_EXPRESSION "ebnn ${PROJECT_VERSION}(\\+[^ ]+)? \\(plugin API [0-9]+\\)")
add_test(NAME "cli: --help lists subcommands" COMMAND ebnn --help)
set_tests_properties("cli: --help lists subcommands" PROPERTIES PASS_REGULAR_EXPRESSION "plugins.*List every plugin")
add_test(NAME "cli: plugins" COMMAND ebnn plugins)
set_tests_properties("cli: plugins" PROPERTIES
  PASS_REGULAR_EXPRESSION "mlp +approximator +[0-9]+ .*ebnn-mlp\\.so"
  ENVIRONMENT "EBNN_PLUGIN_PATH=")
add_test(NAME "cli: a missing plugin folder is named" COMMAND ebnn --plugin-path /nonexistent/dir plugins --search-path)
set_tests_properties("cli: a missing plugin folder is named" PROPERTIES PASS_REGULAR_EXPRESSION "/nonexistent/dir")
add_test(NAME "cli: unknown subcommand fails" COMMAND ebnn frobnicate)
set_tests_properties("cli: unknown subcommand fails" PROPERTIES WILL_FAIL TRUE)

# Each shipped plugin links libebnn_api and no other ebnn library.
add_test(NAME "shipped plugins need only the api library"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/plugins_need_only_api.sh" "${EBNN_PLUGIN_OUTPUT_DIR}")

# Catch2 test names CTest can run (no ';', no leading '-').
add_test(NAME "tests: every Catch2 test name can be run by CTest"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/test_names_run.sh" "${PROJECT_SOURCE_DIR}")
