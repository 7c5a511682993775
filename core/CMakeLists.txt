# libebnn_core: the interfaces, the chain rule, arbitration, plugin loading,
# schemas, model files. It knows no concrete plugin.
file(GLOB EBNN_CORE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp"
                                             "${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp")
add_library(ebnn_core SHARED ${EBNN_CORE_SOURCES})
add_library(ebnn::core ALIAS ebnn_core)
# ebnn::kVersion: the project version plus `git describe --dirty`, refreshed
# at every build (cmake/WriteBuildVersion.cmake).
ebnn_build_version(ebnn_core_version OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/include/ebnn/version.hpp"
  NAMESPACE ebnn NAME kVersion VERSION "${PROJECT_VERSION}" SOURCE_DIR "${PROJECT_SOURCE_DIR}")
add_dependencies(ebnn_core ebnn_core_version)
target_include_directories(ebnn_core PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>"
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>"
  PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(ebnn_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Boost::headers Boost::filesystem fmt::fmt valijson ${CMAKE_DL_LIBS})
target_compile_features(ebnn_core PUBLIC cxx_std_20)
file(RELATIVE_PATH lib_to_plugins "/${CMAKE_INSTALL_LIBDIR}" "/${EBNN_INSTALL_PLUGIN_DIR}")
file(RELATIVE_PATH lib_to_schemas "/${CMAKE_INSTALL_LIBDIR}" "/${EBNN_INSTALL_SCHEMA_DIR}")
target_compile_definitions(ebnn_core PRIVATE
  EBNN_BUILD_PLUGIN_DIR="${EBNN_PLUGIN_OUTPUT_DIR}"
  EBNN_BUILD_CORE_DIR="$<TARGET_FILE_DIR:ebnn_core>"
  EBNN_SOURCE_SCHEMA_DIR="${PROJECT_SOURCE_DIR}/schemas"
  EBNN_INSTALL_LIB_TO_PLUGINS="${lib_to_plugins}"
  EBNN_INSTALL_LIB_TO_SCHEMAS="${lib_to_schemas}")
set_target_properties(ebnn_core PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  INSTALL_RPATH "$ORIGIN")

# The command-line host. Each subcommand is one file in app/.
file(GLOB EBNN_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp")
add_executable(ebnn ${EBNN_APP_SOURCES})
target_link_libraries(ebnn PRIVATE ebnn::core CLI11::CLI11 fmt::fmt)
set_target_properties(ebnn PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin"
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

install(TARGETS ebnn_core EXPORT ebnnTargets
  LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS ebnn RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
install(DIRECTORY include/ebnn DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/include/ebnn/version.hpp"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/ebnn")

# GCC 12 false positive (bug 105329) inside valijson's inlined std::string code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/json_schema.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()
