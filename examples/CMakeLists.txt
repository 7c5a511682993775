# One folder per example. Out-of-tree examples (built against an installed
# ebnn) have no CMakeLists.txt here at the top and are driven by their tests.
ebnn_add_subdirectories()
