ebnn_add_plugin(NAME nearest
  SOURCES plugin.cpp nearest_model.cpp nearest_state.cpp neighbour_index.cpp neighbour_cache.cpp
  SCHEMA nearest.schema.json)
find_package(nanoflann 1.4 REQUIRED)  # Debian: libnanoflann-dev (header-only)
target_link_libraries(ebnn-nearest PRIVATE nanoflann::nanoflann)
