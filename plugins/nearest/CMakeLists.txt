ebnn_add_plugin(NAME nearest
  SOURCES plugin.cpp nearest_model.cpp nearest_state.cpp
  SCHEMA nearest.schema.json)
