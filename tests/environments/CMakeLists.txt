ebnn_add_test(NAME test_environments SOURCES test_simworld.cpp)
# The policies header of simworld is shared with its probe tool.
target_include_directories(test_environments PRIVATE "${PROJECT_SOURCE_DIR}/environments/simworld")
add_dependencies(test_environments ebnn-simworld)
