set(XAVIER_WORLD_SOURCES params.cpp room.cpp sensors.cpp xavier.cpp)
ebnn_add_plugin(NAME xavier
  SOURCES plugin.cpp ${XAVIER_WORLD_SOURCES}
  SCHEMA xavier.schema.json)

# xavier-probe: success rates of a random and a camera-servo policy.
add_executable(xavier-probe probe.cpp params.cpp)
target_link_libraries(xavier-probe PRIVATE ebnn::host)
set_target_properties(xavier-probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
add_dependencies(xavier-probe ebnn-xavier)
