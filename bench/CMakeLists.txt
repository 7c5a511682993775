# ebnn-bench: the mlp plugin timed through the registry and the public
# Approximator interface. bench/run.sh runs it next to the PyTorch peer.
add_executable(ebnn-bench ebnn_bench.cpp cases.cpp)
target_link_libraries(ebnn-bench PRIVATE ebnn::host CLI11::CLI11 fmt::fmt)
target_compile_definitions(ebnn-bench PRIVATE EBNN_BENCH_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases.json")
set_target_properties(ebnn-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
# The plugin is loaded at run time, so building the bench builds it too.
if(TARGET ebnn-mlp)
  add_dependencies(ebnn-bench ebnn-mlp)
endif()

# Smoke tests (not timings): the bench runs end to end on a tiny budget, and a
# bad cases file is refused with its JSON path.
if(EBNN_BUILD_TESTS)
  add_test(NAME bench_smoke
    COMMAND ebnn-bench --seconds 0.001 --filter sim-q/16/ --csv "${CMAKE_CURRENT_BINARY_DIR}/smoke.csv")
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/bad-cases.json" "{\"nets\": [{\"name\": \"x\", \"input\": 0}]}")
  add_test(NAME bench_bad_cases
    COMMAND ebnn-bench --cases "${CMAKE_CURRENT_BINARY_DIR}/bad-cases.json")
  set_tests_properties(bench_bad_cases PROPERTIES
    PASS_REGULAR_EXPRESSION "bad-cases.json: /nets/0: missing \"hidden\"|/nets/0/input: expected a positive integer")
endif()

# ebnn-slopes-bench: Eq. 7 slope computation (rl::td_slopes) on recorded
# episodes of simworld and xavier; bench/compare_slopes.py compares two builds.
add_executable(ebnn-slopes-bench slopes_bench.cpp)
target_link_libraries(ebnn-slopes-bench PRIVATE ebnn::rl ebnn::host CLI11::CLI11 fmt::fmt)
set_target_properties(ebnn-slopes-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
foreach(plugin IN ITEMS ebnn-mlp ebnn-nearest ebnn-simworld ebnn-xavier)
  if(TARGET ${plugin})
    add_dependencies(ebnn-slopes-bench ${plugin})
  endif()
endforeach()
if(EBNN_BUILD_TESTS)
  add_test(NAME bench_slopes_smoke
    COMMAND ebnn-slopes-bench --seconds 0.001 --episodes 2 --filter simworld/mlp/)
endif()

# ebnn-nearest-search-bench: the nearest plugin's neighbour index (its source
# compiled in: the plugin exports only its entry point); bench/nearest_search.sh
# runs it next to scikit-learn.
find_package(nanoflann REQUIRED)
add_executable(ebnn-nearest-search-bench nearest_search_bench.cpp ../plugins/nearest/neighbour_index.cpp)
target_link_libraries(ebnn-nearest-search-bench PRIVATE ebnn::api nanoflann::nanoflann CLI11::CLI11 fmt::fmt)
set_target_properties(ebnn-nearest-search-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
if(EBNN_BUILD_TESTS)
  add_test(NAME bench_nearest_search_smoke
    COMMAND ebnn-nearest-search-bench --seconds 0.001 --dims 4 --sizes 100 --queries 10)
endif()
