ebnn_add_test(NAME test_nearest SOURCES test_nearest.cpp)
add_dependencies(test_nearest ebnn-nearest)

# The plugin's search on its own: its source compiled into the test.
find_package(nanoflann 1.4 REQUIRED)
ebnn_add_test(NAME test_neighbour_index SOURCES neighbour_index_test.cpp ../../plugins/nearest/neighbour_index.cpp)
target_link_libraries(test_neighbour_index PRIVATE nanoflann::nanoflann)
