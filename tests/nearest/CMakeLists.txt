ebnn_add_test(NAME test_nearest SOURCES test_nearest.cpp)
add_dependencies(test_nearest ebnn-nearest)
