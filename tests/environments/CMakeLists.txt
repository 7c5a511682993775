ebnn_add_test(NAME test_environments SOURCES test_simworld.cpp test_simworld_derivatives.cpp test_simworld_worlds.cpp test_xavier.cpp)
# The reference policies of the environments (shared with their probe tools).
target_include_directories(test_environments PRIVATE "${PROJECT_SOURCE_DIR}/environments")
add_dependencies(test_environments ebnn-simworld ebnn-xavier)
# Params::from_json gives the tests the servo policy's view of the parameters.
target_sources(test_environments PRIVATE "${PROJECT_SOURCE_DIR}/environments/xavier/params.cpp")
