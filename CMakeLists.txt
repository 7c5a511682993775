cmake_minimum_required(VERSION 3.25)
project(ebnn VERSION 0.1.0 DESCRIPTION "Explanation-based neural network learning" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)

option(EBNN_BUILD_TESTS "Build the test suite" ON)
option(EBNN_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(valijson REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

# Every plugin of the build lands in one folder, which the registry searches.
set(EBNN_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/plugins")
set(EBNN_INSTALL_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/ebnn/plugins")
set(EBNN_INSTALL_SCHEMA_DIR "${CMAKE_INSTALL_DATADIR}/ebnn/schemas")
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Sanitizers)  # EBNN_SANITIZE, EBNN_BUILD_FUZZERS
include(EbnnPlugin)
include(EbnnMpi)  # EBNN_WITH_MPI
include(Subdirectories)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(environments)
add_subdirectory(examples)

if(EBNN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(EBNN_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

include(BuildSpeed)
ebnn_speed_up_build()  # after every target is defined

install(DIRECTORY schemas/ DESTINATION "${EBNN_INSTALL_SCHEMA_DIR}" FILES_MATCHING PATTERN "*.json")
include(Install)
