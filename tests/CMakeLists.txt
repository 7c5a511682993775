# Catch2 v2 tests, one executable per area (subfolder), registered with CTest
# test case by test case.
find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main and implementation: prebuilt where the package ships them
# (Debian's catch2: Catch2::Catch2WithMain), which saves compiling them
# (20-40 s) in every build; else main.cpp.
if(TARGET Catch2::Catch2WithMain)
  add_library(ebnn_test_main INTERFACE)
  target_link_libraries(ebnn_test_main INTERFACE Catch2::Catch2WithMain)
else()
  add_library(ebnn_test_main OBJECT main.cpp)
  target_link_libraries(ebnn_test_main PUBLIC Catch2::Catch2)
endif()

# ebnn_add_test(NAME <name> SOURCES <src>... [LIBS <lib>...])
function(ebnn_add_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ebnn_test_main ebnn::experiment ebnn::testing Catch2::Catch2 ${ARG_LIBS})
  target_include_directories(${ARG_NAME} PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
  target_compile_definitions(${ARG_NAME} PRIVATE
    EBNN_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test-plugins"
    EBNN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EBNN_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # --warn NoTests: a name that matches no test case fails instead of passing empty.
  catch_discover_tests(${ARG_NAME} TEST_PREFIX "${ARG_NAME}: " EXTRA_ARGS --warn NoTests
    PROPERTIES ENVIRONMENT "EBNN_PLUGIN_PATH=;EBNN_SCHEMA_DIR=${PROJECT_SOURCE_DIR}/schemas")
endfunction()

# ebnn_test_uses_plugins(<test> <definition> <name>...): build <test> after
# each named plugin that this build has, and tell it which they are as the
# comma-separated compile definition <definition>.
function(ebnn_test_uses_plugins test definition)
  set(built "")
  foreach(name IN LISTS ARGN)
    if(TARGET ebnn-${name})
      add_dependencies(${test} ebnn-${name})
      list(APPEND built "${name}")
    endif()
  endforeach()
  list(JOIN built "," built)
  target_compile_definitions(${test} PRIVATE ${definition}="${built}")
endfunction()

ebnn_add_subdirectories()
