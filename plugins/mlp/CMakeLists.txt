# The `mlp` approximator. Its sources (all but the entry point) form an
# object library so tests/mlp can link the internals (exact weight gradients
# are checked there) without compiling the Eigen-heavy files twice.
add_library(ebnn_mlp_objects OBJECT
  network.cpp scaler.cpp sigmoid.cpp slope_gradient.cpp optimizer.cpp trainer.cpp mlp_model.cpp
  batch_passes.cpp batch_passes_baseline.cpp)
set_target_properties(ebnn_mlp_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(ebnn_mlp_objects PUBLIC ebnn::api)
target_include_directories(ebnn_mlp_objects INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")

# The batched derivative passes once more for AVX2 with FMA, picked at run
# time (batch_passes.hpp). Only this file gets the flags; tests/mlp checks
# that its object defines no code outside its own namespaces. Without
# exceptions (the passes throw none) Eigen's allocation failure is not a
# `throw std::bad_alloc()`, whose constructor the object would otherwise define.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mfma" EBNN_CXX_HAS_AVX2_FMA)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND EBNN_CXX_HAS_AVX2_FMA)
  target_sources(ebnn_mlp_objects PRIVATE batch_passes_avx2.cpp)
  # Optimised in every build type: at -O0 std::min and std::max are
  # emitted, not inlined, and would be shared. No precompiled header
  # (sanitizer builds have one): it would bring Eigen in before the renaming.
  # Never in a unity batch: the renaming would reach the other files.
  set_source_files_properties(batch_passes_avx2.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx2;-mfma;-fno-exceptions;$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O2>"
    SKIP_PRECOMPILE_HEADERS ON
    SKIP_UNITY_BUILD_INCLUSION ON)
  set_source_files_properties(batch_passes_baseline.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  set_source_files_properties(batch_passes.cpp PROPERTIES COMPILE_DEFINITIONS EBNN_MLP_AVX2_COPY=1)
  set(EBNN_MLP_AVX2_COPY ON CACHE INTERNAL "the mlp plugin has an AVX2 copy of its batched passes")
else()
  set(EBNN_MLP_AVX2_COPY OFF CACHE INTERNAL "the mlp plugin has an AVX2 copy of its batched passes")
endif()

ebnn_add_plugin(NAME mlp
  SOURCES plugin.cpp $<TARGET_OBJECTS:ebnn_mlp_objects>
  SCHEMA mlp.schema.json)
