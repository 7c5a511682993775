# The committed quick paper results (examples/paper/results/quick/*.csv) come
# out byte for byte from this build: the guard of every behaviour-preserving
# refactor (issue: "must not change behaviour").
add_test(NAME "paper: quick results reproduce byte for byte"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/quick_results_identical.sh" "${CMAKE_BINARY_DIR}")
set_tests_properties("paper: quick results reproduce byte for byte" PROPERTIES
  LABELS paper TIMEOUT 600 ENVIRONMENT "EBNN_PLUGIN_PATH=")
