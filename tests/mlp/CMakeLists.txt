# The mlp plugin: derivatives, exact Tangent-Prop weight gradients, learning
# with slopes, persistence, parameter errors, determinism and thread safety.
# The gradient test links the plugin's internals (ebnn_mlp_objects); the rest
# load ebnn-mlp.so through the registry like any host.
ebnn_add_test(NAME test_mlp
  SOURCES derivatives_test.cpp gradient_test.cpp fit_test.cpp persistence_test.cpp
          params_test.cpp threads_test.cpp conformance_test.cpp
          trainer_test.cpp sigmoid_test.cpp batch_passes_test.cpp
  LIBS ebnn_mlp_objects ebnn::heap_counter_hook)  # the conformance check counts allocations
add_dependencies(test_mlp ebnn-mlp)

# Its own executable: nothing else runs in it while it counts allocations.
ebnn_add_test(NAME test_mlp_alloc SOURCES alloc_test.cpp LIBS ebnn_mlp_objects ebnn::heap_counter_hook)
add_dependencies(test_mlp_alloc ebnn-mlp)

# The AVX2 copy of the batched passes shares no code with the rest of the plugin.
if(EBNN_MLP_AVX2_COPY)
  add_test(NAME mlp_avx2_copy_symbols
    COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<JOIN:$<TARGET_OBJECTS:ebnn_mlp_objects>,|>"
            -DPICK=batch_passes_avx2 "-DOWN=ebnn_mlp_avx2_Eigen|_ZN4ebnn3mlp5batch4avx2"
            -P ${PROJECT_SOURCE_DIR}/cmake/CheckTargetCopy.cmake)
endif()
