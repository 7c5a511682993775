ebnn_add_test(NAME test_nearest SOURCES test_nearest.cpp)
add_dependencies(test_nearest ebnn-nearest)

# The plugin's search on its own: its source compiled into the test.
find_package(nanoflann 1.4 REQUIRED)
ebnn_add_test(NAME test_neighbour_index SOURCES neighbour_index_test.cpp neighbour_cache_test.cpp
  ../../plugins/nearest/neighbour_index.cpp ../../plugins/nearest/neighbour_cache.cpp)
target_link_libraries(test_neighbour_index PRIVATE nanoflann::nanoflann)
# The plugin's files stay files of their own, as in the plugin: in a unity
# batch GCC warns that their anonymous-namespace types are used in a header.
set_source_files_properties(../../plugins/nearest/neighbour_index.cpp ../../plugins/nearest/neighbour_cache.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
