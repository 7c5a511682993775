ebnn_add_test(NAME test_core SOURCES
  arbitration_test.cpp oracle_arbitration_test.cpp binary_io_test.cpp chain_test.cpp files_test.cpp hash_test.cpp model_file_test.cpp
  random_test.cpp registry_test.cpp schema_test.cpp training_set_test.cpp)
add_dependencies(test_core ebnn_test_plugins)
# Chains on per-thread scratch: counts this thread's heap allocations.
ebnn_add_test(NAME test_core_scratch SOURCES chain_scratch_test.cpp LIBS ebnn::heap_counter_hook)
