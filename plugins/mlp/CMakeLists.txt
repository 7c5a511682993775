# The `mlp` approximator. Its sources (all but the entry point) form an
# object library so tests/mlp can link the internals (exact weight gradients
# are checked there) without compiling the Eigen-heavy files twice.
add_library(ebnn_mlp_objects OBJECT
  network.cpp scaler.cpp sigmoid.cpp slope_gradient.cpp optimizer.cpp trainer.cpp mlp_model.cpp)
set_target_properties(ebnn_mlp_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(ebnn_mlp_objects PUBLIC ebnn::api)
target_include_directories(ebnn_mlp_objects INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")

ebnn_add_plugin(NAME mlp
  SOURCES plugin.cpp $<TARGET_OBJECTS:ebnn_mlp_objects>
  SCHEMA mlp.schema.json)
