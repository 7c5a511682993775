# ebnn-bench: the mlp plugin timed through the registry and the public
# Approximator interface. bench/run.sh runs it next to the PyTorch peer.
add_executable(ebnn-bench ebnn_bench.cpp cases.cpp)
target_link_libraries(ebnn-bench PRIVATE ebnn::core CLI11::CLI11 fmt::fmt)
target_compile_definitions(ebnn-bench PRIVATE EBNN_BENCH_CASES="${CMAKE_CURRENT_SOURCE_DIR}/cases.json")
set_target_properties(ebnn-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
# The plugin is loaded at run time, so building the bench builds it too.
if(TARGET ebnn-mlp)
  add_dependencies(ebnn-bench ebnn-mlp)
endif()
