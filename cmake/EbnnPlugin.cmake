# ebnn_add_plugin(NAME <name> SOURCES <src>... [SCHEMA <file.json>] [VERSION <x.y.z>] [NO_INSTALL])
#
# Builds the plugin library ebnn-<name>.so with the flags every plugin needs:
# hidden visibility (only ebnn_plugin_entry is exported), position-independent
# code, linked to ebnn::api alone. SCHEMA embeds the JSON Schema file as the string
# constant `ebnn_plugin_schema::text` in the generated header
# <ebnn_plugin_schema.hpp>, so the exported schema and the shipped file can
# never differ. The generated header <ebnn_plugin_version.hpp> holds
# `ebnn_plugin_build::version`: VERSION (default: the project's version) plus
# `git describe --dirty` of the plugin's sources, refreshed at every build;
# pass it as the plugin's version, so a changed plugin never claims an old
# version (result records and domain-theory caches key on it).
set(_EBNN_WRITE_BUILD_VERSION "${CMAKE_CURRENT_LIST_DIR}/WriteBuildVersion.cmake")

# ebnn_build_version(<target> OUTPUT <header> NAMESPACE <ns> NAME <constant>
#                    VERSION <x.y.z> SOURCE_DIR <dir>): a custom target that
# (re)writes the header at every build, through WriteBuildVersion.cmake.
function(ebnn_build_version target)
  cmake_parse_arguments(ARG "" "OUTPUT;NAMESPACE;NAME;VERSION;SOURCE_DIR" "" ${ARGN})
  add_custom_target(${target}
    COMMAND "${CMAKE_COMMAND}" -DSOURCE_DIR=${ARG_SOURCE_DIR} -DBASE_VERSION=${ARG_VERSION}
            -DOUTPUT=${ARG_OUTPUT} -DNAMESPACE=${ARG_NAMESPACE} -DNAME=${ARG_NAME}
            -P "${_EBNN_WRITE_BUILD_VERSION}"
    BYPRODUCTS "${ARG_OUTPUT}"
    COMMENT "" VERBATIM)
endfunction()

function(ebnn_add_plugin)
  cmake_parse_arguments(ARG "NO_INSTALL" "NAME;SCHEMA;VERSION" "SOURCES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "ebnn_add_plugin: NAME and SOURCES are required")
  endif()
  set(target "ebnn-${ARG_NAME}")
  add_library(${target} MODULE ${ARG_SOURCES})
  if(NOT DEFINED EBNN_PLUGIN_OUTPUT_DIR)
    set(EBNN_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/plugins")
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "ebnn-${ARG_NAME}"
    LIBRARY_OUTPUT_DIRECTORY "${EBNN_PLUGIN_OUTPUT_DIR}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    POSITION_INDEPENDENT_CODE ON
    # Installed at <libdir>/ebnn/plugins: find libebnn_api in <libdir> even
    # when a host other than `ebnn` loads the plugin.
    INSTALL_RPATH "$ORIGIN/../..")
  target_compile_features(${target} PRIVATE cxx_std_20)
  target_link_libraries(${target} PRIVATE ebnn::api)
  target_link_options(${target} PRIVATE "-Wl,--no-undefined")
  set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/${target}-generated")
  if(NOT ARG_VERSION)
    set(ARG_VERSION "${PROJECT_VERSION}")
  endif()
  if(NOT ARG_VERSION)
    set(ARG_VERSION "0.0.0")
  endif()
  ebnn_build_version(${target}-version OUTPUT "${gen_dir}/ebnn_plugin_version.hpp"
    NAMESPACE ebnn_plugin_build NAME version VERSION "${ARG_VERSION}"
    SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  add_dependencies(${target} ${target}-version)
  target_include_directories(${target} PRIVATE "${gen_dir}")
  if(ARG_SCHEMA)
    get_filename_component(schema_path "${ARG_SCHEMA}" ABSOLUTE)
    file(READ "${schema_path}" EBNN_SCHEMA_TEXT)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${schema_path}")
    file(CONFIGURE OUTPUT "${gen_dir}/ebnn_plugin_schema.hpp" CONTENT
"#pragma once
// Generated from ${schema_path} by ebnn_add_plugin; do not edit.
namespace ebnn_plugin_schema {
inline constexpr const char* text = R\"ebnn_schema(${EBNN_SCHEMA_TEXT})ebnn_schema\";
}
" @ONLY)
  endif()
  if(NOT ARG_NO_INSTALL)
    if(NOT DEFINED EBNN_INSTALL_PLUGIN_DIR)
      set(EBNN_INSTALL_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/ebnn/plugins")
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION "${EBNN_INSTALL_PLUGIN_DIR}")
  endif()
endfunction()
