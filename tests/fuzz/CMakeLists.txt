# libFuzzer targets (tests/fuzz/README.md). Built only with clang and
# -DEBNN_BUILD_FUZZERS=ON (cmake/Sanitizers.cmake), normally together with
# -DEBNN_SANITIZE=address,undefined; every other build skips this folder.
if(NOT EBNN_BUILD_FUZZERS)
  return()
endif()

# libFuzzer itself (its main() and engine). Linked as an archive after the
# objects rather than with -fsanitize=fuzzer, which puts libFuzzer and
# libstdc++ ahead of the shared sanitizer runtime on the link line: ASan then
# refuses to start, its runtime not being the first library loaded.
execute_process(COMMAND "${CMAKE_CXX_COMPILER}" -print-file-name=libclang_rt.fuzzer-${CMAKE_SYSTEM_PROCESSOR}.a
                OUTPUT_VARIABLE EBNN_LIBFUZZER OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT EXISTS "${EBNN_LIBFUZZER}")
  message(FATAL_ERROR "EBNN_BUILD_FUZZERS: libFuzzer is not installed (Debian: libclang-rt-<clang version>-dev)")
endif()

# ebnn_add_fuzzer(<name> LIBS <lib>...): fuzz_<name> from <name>_fuzzer.cpp,
# into <build>/bin, run by .ci/fuzz on corpus/<name>/ with <name>.dict.
function(ebnn_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzzer.cpp fuzz_support.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ebnn::experiment ebnn::testing ${ARG_LIBS} "${EBNN_LIBFUZZER}")
  target_compile_definitions(fuzz_${name} PRIVATE EBNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()

ebnn_add_fuzzer(experiment_config)
ebnn_add_fuzzer(model_file)
ebnn_add_fuzzer(domain_theory_manifest)
ebnn_add_fuzzer(cup_rules LIBS ebnn::cup)

# The config and model fuzzers load the real plugins through the registry.
foreach(target fuzz_experiment_config fuzz_model_file fuzz_domain_theory_manifest)
  foreach(plugin mlp nearest simworld xavier)
    if(TARGET ebnn-${plugin})
      add_dependencies(${target} ebnn-${plugin})
    endif()
  endforeach()
endforeach()
