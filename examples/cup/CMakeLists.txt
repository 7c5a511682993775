# The cup example (paper Section 2, Figs. 1-5): symbolic EBL and EBNN side
# by side. libebnn_cup holds the pieces (tested in tests/cup); ebnn-cup is
# the tutorial's command line.
file(GLOB EBNN_CUP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(ebnn_cup STATIC ${EBNN_CUP_SOURCES})
add_library(ebnn::cup ALIAS ebnn_cup)
target_include_directories(ebnn_cup PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
# ebnn::experiment for its statistics (bootstrap intervals, the Wilcoxon test).
target_link_libraries(ebnn_cup PUBLIC ebnn::ebl ebnn::host ebnn::testing ebnn::experiment PRIVATE fmt::fmt)
target_compile_definitions(ebnn_cup PUBLIC EBNN_CUP_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# The config schema belongs to the example; the library carries it
# (<cup_schema.hpp>), so ebnn-cup needs no schema folder wherever it runs.
ebnn_embed_text(cup.schema.json OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/generated/cup_schema.hpp"
  NAMESPACE ebnn::cup::schema_file)
target_include_directories(ebnn_cup PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")

add_executable(ebnn-cup app/main.cpp)
target_link_libraries(ebnn-cup PRIVATE ebnn::cup CLI11::CLI11 fmt::fmt)
set_target_properties(ebnn-cup PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
# The EBNN half creates its networks through the registry; build the plugin with it.
if(TARGET ebnn-mlp)
  add_dependencies(ebnn-cup ebnn-mlp)
endif()
