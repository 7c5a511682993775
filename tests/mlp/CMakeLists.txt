# The mlp plugin: derivatives, exact Tangent-Prop weight gradients, learning
# with slopes, persistence, parameter errors, determinism and thread safety.
# The gradient test links the plugin's internals (ebnn_mlp_objects); the rest
# load ebnn-mlp.so through the registry like any host.
ebnn_add_test(NAME test_mlp
  SOURCES derivatives_test.cpp gradient_test.cpp fit_test.cpp persistence_test.cpp
          params_test.cpp threads_test.cpp conformance_test.cpp
          trainer_test.cpp sigmoid_test.cpp
  LIBS ebnn_mlp_objects ebnn::heap_counter_hook)  # the conformance check counts allocations
add_dependencies(test_mlp ebnn-mlp)

# Its own executable: nothing else runs in it while it counts allocations.
ebnn_add_test(NAME test_mlp_alloc SOURCES alloc_test.cpp LIBS ebnn_mlp_objects ebnn::heap_counter_hook)
add_dependencies(test_mlp_alloc ebnn-mlp)
