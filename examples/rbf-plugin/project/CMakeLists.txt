# A third-party approximator plugin, built only against an INSTALLED ebnn:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ebnn prefix>
#   cmake --build build
#   <ebnn prefix>/bin/ebnn --plugin-path build/plugins check-plugin rbf
cmake_minimum_required(VERSION 3.25)
project(ebnn_rbf_plugin VERSION 0.1.0 LANGUAGES CXX)

# A plugin needs the api library alone (the interfaces it implements).
find_package(ebnn 0.1 CONFIG REQUIRED COMPONENTS api)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

# Lands in ${CMAKE_BINARY_DIR}/plugins/ebnn-rbf.so; `cmake --install` puts it
# into <prefix>/lib/ebnn/plugins, where an ebnn installed there finds it.
ebnn_add_plugin(NAME rbf
  SOURCES rbf_network.cpp rbf_plugin.cpp
  SCHEMA rbf.schema.json)
