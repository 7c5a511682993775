# Statistics of the summary: bootstrap intervals, medians, the Wilcoxon
# signed-rank test against reference values, paired comparisons, take-off
# counts and warnings in summary.json, the printed table and summary.csv;
# the learning curves of `ebnn plot` and the command itself; `ebnn inspect-dt`;
# `ebnn claims` (measures, verdicts, the claims file, the command on a real run).
ebnn_add_test(NAME test_stats SOURCES statistics_test.cpp summary_test.cpp summary_config_test.cpp
  learning_curves_test.cpp rank_correlation_test.cpp claims_test.cpp claims_file_test.cpp claims_csv_test.cpp claims_verdicts_test.cpp)
target_include_directories(test_stats PRIVATE "${PROJECT_SOURCE_DIR}/tests/rl")
if(TARGET ebnn_test_plugins)
  add_dependencies(test_stats ebnn_test_plugins)
endif()
add_test(NAME "stats: ebnn plot" COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/plot_command_test.sh" "$<TARGET_FILE:ebnn>")
set_tests_properties("stats: ebnn plot" PROPERTIES LABELS stats TIMEOUT 60)
add_test(NAME "stats: ebnn inspect-dt"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/inspect_dt_test.sh" "$<TARGET_FILE:ebnn>" "${CMAKE_BINARY_DIR}/test-plugins")
set_tests_properties("stats: ebnn inspect-dt" PROPERTIES LABELS stats TIMEOUT 60 ENVIRONMENT "EBNN_PLUGIN_PATH=")
add_test(NAME "stats: ebnn claims" COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/claims_command_test.sh" "$<TARGET_FILE:ebnn>")
set_tests_properties("stats: ebnn claims" PROPERTIES LABELS stats TIMEOUT 300
  ENVIRONMENT "EBNN_PLUGIN_PATH=;EBNN_SCHEMA_DIR=${PROJECT_SOURCE_DIR}/schemas")
