# A minimal program against the INSTALLED package: proves ebnn::host links
# into executables too and reports where an installed host library looks for things.
cmake_minimum_required(VERSION 3.25)
project(ebnn_sdk_consumer LANGUAGES CXX)
find_package(ebnn CONFIG REQUIRED)
add_executable(where where.cpp)
target_link_libraries(where PRIVATE ebnn::host)
