ebnn_add_plugin(NAME simworld
  SOURCES plugin.cpp params.cpp simworld.cpp derivatives.cpp
  SCHEMA simworld.schema.json)

# simworld-probe: success rate and episode length of a random and a
# hand-written heading-to-goal policy (the numbers quoted in the docs).
add_executable(simworld-probe probe.cpp params.cpp)
target_link_libraries(simworld-probe PRIVATE ebnn::host)
set_target_properties(simworld-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
add_dependencies(simworld-probe ebnn-simworld)
