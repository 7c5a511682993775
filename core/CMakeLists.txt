# The framework's libraries, one folder each, with one-way dependencies:
#
#   api         types, models, approximators, environments, errors, random
#               streams, binary I/O, the plugin contract   (plugins link this alone)
#   host        plugin registry, JSON Schema validation, model files, atomic files  -> api
#   ebl         explanations, explanation chains, arbitration (Eqs. 1, 6)          -> api
#   rl          Q-functions, action models, TD(lambda) targets and slopes (Eqs. 4, 7),
#               exploration, the learner                                            -> ebl, api
#   experiment  config -> plan, domain-theory store, runner, result files        -> rl, host
#   testing     conformance checkers, finite differences                         -> host, api
#   app/        the `ebnn` program                                      -> experiment, testing
#
# A library's headers are core/<library>/include/ebnn/..., its sources
# core/<library>/src/. Each is a shared library libebnn_<library>.so, exported
# as the component ebnn::<library> of the installed package.
set(EBNN_LIBRARIES api host ebl rl experiment testing)
set(EBNN_LIBRARY_OUTPUT_DIR "${CMAKE_BINARY_DIR}/lib")

# ebnn_add_library(<name> PUBLIC <targets>... PRIVATE <targets>...)
function(ebnn_add_library name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  set(dir "${CMAKE_CURRENT_SOURCE_DIR}/${name}")
  file(GLOB sources CONFIGURE_DEPENDS "${dir}/src/*.cpp")
  add_library(ebnn_${name} SHARED ${sources})
  add_library(ebnn::${name} ALIAS ebnn_${name})
  target_include_directories(ebnn_${name}
    PUBLIC "$<BUILD_INTERFACE:${dir}/include>" "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
    PRIVATE "${dir}/src")
  target_link_libraries(ebnn_${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_compile_features(ebnn_${name} PUBLIC cxx_std_20)
  set_target_properties(ebnn_${name} PROPERTIES
    EXPORT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY "${EBNN_LIBRARY_OUTPUT_DIR}"
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    INSTALL_RPATH "$ORIGIN")
  install(TARGETS ebnn_${name} EXPORT ebnnTargets
    LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(DIRECTORY "${dir}/include/ebnn" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
endfunction()

ebnn_add_library(api PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# ebnn::kVersion: the project version plus `git describe --dirty`, refreshed
# at every build (cmake/WriteBuildVersion.cmake).
ebnn_build_version(ebnn_api_version OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/api/include/ebnn/version.hpp"
  NAMESPACE ebnn NAME kVersion VERSION "${PROJECT_VERSION}" SOURCE_DIR "${PROJECT_SOURCE_DIR}")
add_dependencies(ebnn_api ebnn_api_version)
target_include_directories(ebnn_api PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/api/include>")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/api/include/ebnn/version.hpp"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/ebnn")

ebnn_add_library(host PUBLIC ebnn::api PRIVATE Boost::headers Boost::filesystem valijson ${CMAKE_DL_LIBS})
# The registry finds the plugins and schemas of the build tree, or of the
# installation that holds this library.
file(RELATIVE_PATH lib_to_plugins "/${CMAKE_INSTALL_LIBDIR}" "/${EBNN_INSTALL_PLUGIN_DIR}")
file(RELATIVE_PATH lib_to_schemas "/${CMAKE_INSTALL_LIBDIR}" "/${EBNN_INSTALL_SCHEMA_DIR}")
target_compile_definitions(ebnn_host PRIVATE
  EBNN_BUILD_PLUGIN_DIR="${EBNN_PLUGIN_OUTPUT_DIR}"
  EBNN_BUILD_CORE_DIR="$<TARGET_FILE_DIR:ebnn_host>"
  EBNN_SOURCE_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schemas"
  EBNN_INSTALL_LIB_TO_PLUGINS="${lib_to_plugins}"
  EBNN_INSTALL_LIB_TO_SCHEMAS="${lib_to_schemas}")
# GCC 12 false positive (bug 105329) inside valijson's inlined std::string code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(host/src/json_schema.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()

ebnn_add_library(ebl PUBLIC ebnn::api PRIVATE fmt::fmt)
ebnn_add_library(rl PUBLIC ebnn::ebl PRIVATE fmt::fmt)
ebnn_add_library(experiment PUBLIC ebnn::rl ebnn::host PRIVATE fmt::fmt Boost::headers)
# MPI ranks as workers of `ebnn run` (cmake/EbnnMpi.cmake, docs/cluster.md).
ebnn_use_mpi(ebnn_experiment experiment/src/mpi_scheduler.cpp experiment/src/mpi_runtime.cpp)
ebnn_add_library(testing PUBLIC ebnn::host PRIVATE fmt::fmt)

# Counting heap allocations needs the program to replace malloc
# (testing/include/ebnn/heap_counter.hpp): programs that run the conformance
# checks link this object library.
add_library(ebnn_heap_counter_hook OBJECT testing/hook/heap_counter_hook.cpp)
add_library(ebnn::heap_counter_hook ALIAS ebnn_heap_counter_hook)
target_link_libraries(ebnn_heap_counter_hook PUBLIC ebnn::testing)
set_target_properties(ebnn_heap_counter_hook PROPERTIES EXPORT_NAME heap_counter_hook)
install(TARGETS ebnn_heap_counter_hook EXPORT ebnnTargets
  OBJECTS DESTINATION "${CMAKE_INSTALL_LIBDIR}/ebnn/objects")

# The command-line host. Each subcommand is one file in app/.
file(GLOB EBNN_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp")
add_executable(ebnn ${EBNN_APP_SOURCES})
target_link_libraries(ebnn PRIVATE ebnn::experiment ebnn::testing ebnn::heap_counter_hook
  CLI11::CLI11 fmt::fmt)
set_target_properties(ebnn PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS ebnn RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
