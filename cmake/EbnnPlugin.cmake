# ebnn_add_plugin(NAME <name> SOURCES <src>... [SCHEMA <file.json>] [VERSION <x.y.z>] [NO_INSTALL])
#
# Builds the plugin library ebnn-<name>.so with the flags every plugin needs:
# hidden visibility (only ebnn_plugin_entry is exported), position-independent
# code, linked to ebnn::api alone. SCHEMA (kept beside the plugin's sources)
# embeds the JSON Schema file as the string constant `ebnn_plugin_schema::text`
# in the generated header <ebnn_plugin_schema.hpp>, so the exported schema and
# the shipped file can never differ; unless NO_INSTALL, the file is installed
# for readers as <datadir>/ebnn/schemas/plugins/<name>.schema.json. The
# generated header <ebnn_plugin_version.hpp> holds `ebnn_plugin_build::version`: VERSION (default: the project's version) plus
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

# ebnn_embed_text(<file> OUTPUT <header> NAMESPACE <ns> [CREATOR <what>]): writes
# <header> holding `inline constexpr const char* <ns>::text`, the contents of
# <file> (a JSON Schema, say), so a library carries the file it needs and
# finds it wherever it is installed. Rewritten when <file> changes.
function(ebnn_embed_text file)
  cmake_parse_arguments(ARG "" "OUTPUT;NAMESPACE;CREATOR" "" ${ARGN})
  if(NOT ARG_OUTPUT OR NOT ARG_NAMESPACE)
    message(FATAL_ERROR "ebnn_embed_text: OUTPUT and NAMESPACE are required")
  endif()
  if(NOT ARG_CREATOR)
    set(ARG_CREATOR ebnn_embed_text)
  endif()
  get_filename_component(path "${file}" ABSOLUTE)
  file(READ "${path}" embedded_text)
  # The text goes into a raw string literal, which its closing sequence would end.
  if(embedded_text MATCHES "\\)ebnn_text\"")
    message(FATAL_ERROR "ebnn_embed_text: ${path} contains the sequence )ebnn_text\"")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
  set(namespace "${ARG_NAMESPACE}")
  set(creator "${ARG_CREATOR}")
  # @ONLY and one substitution pass: the text itself is copied verbatim.
  file(CONFIGURE OUTPUT "${ARG_OUTPUT}" CONTENT
"#pragma once
// Generated from @path@ by @creator@; do not edit.
namespace @namespace@ {
inline constexpr const char* text = R\"ebnn_text(@embedded_text@)ebnn_text\";
}
" @ONLY)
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
    ebnn_embed_text("${ARG_SCHEMA}" OUTPUT "${gen_dir}/ebnn_plugin_schema.hpp"
      NAMESPACE ebnn_plugin_schema CREATOR ebnn_add_plugin)
  endif()
  if(NOT ARG_NO_INSTALL)
    if(NOT DEFINED EBNN_INSTALL_PLUGIN_DIR)
      set(EBNN_INSTALL_PLUGIN_DIR "${CMAKE_INSTALL_LIBDIR}/ebnn/plugins")
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION "${EBNN_INSTALL_PLUGIN_DIR}")
    if(ARG_SCHEMA)
      if(NOT DEFINED EBNN_INSTALL_SCHEMA_DIR)
        if(NOT CMAKE_INSTALL_DATADIR)
          include(GNUInstallDirs)
        endif()
        set(EBNN_INSTALL_SCHEMA_DIR "${CMAKE_INSTALL_DATADIR}/ebnn/schemas")
      endif()
      install(FILES "${ARG_SCHEMA}" DESTINATION "${EBNN_INSTALL_SCHEMA_DIR}/plugins"
        RENAME "${ARG_NAME}.schema.json")
    endif()
  endif()
endfunction()
