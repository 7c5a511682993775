# Saved policies: `ebnn run --save-q` (the runner's hook, the saved Q's
# files, resume), reloading and evaluating them (the run's own results
# again, exactly), greedy trajectories and the environments' maps; the
# commands `ebnn evaluate` and `ebnn trajectory` on good and bad input.
ebnn_add_test(NAME test_policies SOURCES saved_q_test.cpp trajectory_test.cpp)
target_include_directories(test_policies PRIVATE "${PROJECT_SOURCE_DIR}/tests/rl")
foreach(dep ebnn ebnn-mlp ebnn-nearest ebnn-simworld ebnn-xavier)
  if(TARGET ${dep})
    add_dependencies(test_policies ${dep})
  endif()
endforeach()
add_test(NAME "policies: ebnn evaluate and ebnn trajectory"
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/policy_commands_test.sh" "$<TARGET_FILE:ebnn>")
set_tests_properties("policies: ebnn evaluate and ebnn trajectory" PROPERTIES LABELS policies TIMEOUT 120
  ENVIRONMENT "EBNN_PLUGIN_PATH=;EBNN_SCHEMA_DIR=${PROJECT_SOURCE_DIR}/schemas")
