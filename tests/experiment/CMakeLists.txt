# The experiment library's run folders and command-line overrides (issue:
# safe resumable run folders, overrides and sweeps): refusing, resuming and
# overwriting run folders, unit files read back exactly, provenance, the
# resolved config rerun, --set/--episodes/--sweep. Whole-program cases
# (kill -9 and --resume, progress on stderr) are in tests/hostile.
ebnn_add_test(NAME test_experiment SOURCES run_folder_test.cpp overrides_test.cpp)
target_include_directories(test_experiment PRIVATE "${PROJECT_SOURCE_DIR}/tests/rl")
if(TARGET ebnn_test_plugins)
  add_dependencies(test_experiment ebnn_test_plugins)
endif()
