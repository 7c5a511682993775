# One folder per plugin, each built with ebnn_add_plugin().
ebnn_add_subdirectories()
