# Installs the CMake package `ebnn` so an outside project can write
#   find_package(ebnn CONFIG REQUIRED)
#   ebnn_add_plugin(NAME mine SOURCES mine.cpp SCHEMA mine.schema.json)
# and get the imported targets ebnn::api, ebnn::host, ebnn::ebl, ebnn::rl,
# ebnn::experiment, ebnn::testing (components of the package) plus the plugin
# helper. The libraries, their headers, the `ebnn` program, the shipped
# plugins and the schemas are installed by their own folders; this file adds
# the package.
include(CMakePackageConfigHelpers)

set(EBNN_INSTALL_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ebnn")

install(EXPORT ebnnTargets
  NAMESPACE ebnn::
  FILE ebnnTargets.cmake
  DESTINATION "${EBNN_INSTALL_CMAKE_DIR}")

configure_package_config_file(
  "${CMAKE_CURRENT_LIST_DIR}/ebnnConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/ebnnConfig.cmake"
  INSTALL_DESTINATION "${EBNN_INSTALL_CMAKE_DIR}"
  PATH_VARS EBNN_INSTALL_PLUGIN_DIR EBNN_INSTALL_SCHEMA_DIR)
# The plugin API is checked at load time (kPluginApiVersion); the package
# version only promises source compatibility within a minor series while 0.x.
write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/ebnnConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/ebnnConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/ebnnConfigVersion.cmake"
  "${CMAKE_CURRENT_LIST_DIR}/EbnnPlugin.cmake"
  "${CMAKE_CURRENT_LIST_DIR}/WriteBuildVersion.cmake"
  DESTINATION "${EBNN_INSTALL_CMAKE_DIR}")
