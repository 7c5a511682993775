# Paper reproduction (examples/paper/README.md): one helper the experiment
# runner lacks, training under one environment and testing under others.
add_executable(ebnn-paper-generalize tools/generalize.cpp)
target_link_libraries(ebnn-paper-generalize PRIVATE ebnn::core fmt::fmt)
set_target_properties(ebnn-paper-generalize PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
