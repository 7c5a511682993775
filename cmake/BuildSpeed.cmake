# Build-time savings that leave the compiled code of the Release core and
# plugins as it is (the committed paper results depend on it): precompiled
# headers and lighter flags for test code, and precompiled headers for every
# target of a sanitizer build. Measured: .ci/README.md.
#
#   -DEBNN_PRECOMPILE_HEADERS=ON|OFF   precompiled headers; default ON in a
#       sanitizer build (EBNN_SANITIZE), OFF otherwise: with them, GCC 12 at
#       -O2/-O3 warns a false -Warray-bounds in tests/core/registry_test.cpp
#       (std::string's inlined memcpy), and the Release build without them
#       checks that every file includes what it uses.
if(EBNN_SANITIZE)
  set(_ebnn_pch_default ON)
else()
  set(_ebnn_pch_default OFF)
endif()
option(EBNN_PRECOMPILE_HEADERS "Precompile the heavy common headers (test targets; every target of a sanitizer build)" ${_ebnn_pch_default})

#   -DEBNN_UNITY_BUILD_TESTS=ON|OFF   each test program's files compiled
#       as batches of 8 (CMake's unity build): one parse of the common
#       headers and one instantiation of their templates per batch. Default
#       ON. A file's anonymous namespace and `using` lines are then shared
#       with the other files of its batch, so helpers of different test
#       files need different names.
option(EBNN_UNITY_BUILD_TESTS "Compile each test program's files in batches of 8 (one parse of the common headers per batch)" ON)

# What nearly every file includes, directly or through ebnn/types.hpp and
# the JSON-reading headers: parsing these costs 4-5 s per file, more than
# most files' own code. The headers of this project stay out (a change to one
# would rebuild every precompiled header).
set(EBNN_PCH_HEADERS <algorithm> <filesystem> <functional> <map> <memory> <string> <vector>
                     <nlohmann/json.hpp> <Eigen/Core>)
# A precompiled header is built once per target and costs about as much as
# one file's parse: only targets with this many C++ files gain from one.
set(EBNN_PCH_MIN_SOURCES 3)

# _ebnn_cxx_source_count(<target> <out>): the number of C++ files <target> compiles.
function(_ebnn_cxx_source_count target out)
  get_target_property(sources ${target} SOURCES)
  set(n 0)
  foreach(source IN LISTS sources)
    get_source_file_property(header_only "${source}" TARGET_DIRECTORY ${target} HEADER_FILE_ONLY)
    if(source MATCHES "\\.(cpp|cc|cxx)$" AND NOT header_only)
      math(EXPR n "${n} + 1")
    endif()
  endforeach()
  set(${out} ${n} PARENT_SCOPE)
endfunction()

# _ebnn_targets_under(<dir> <out>): the build-system targets of <dir> and its subfolders.
function(_ebnn_targets_under dir out)
  get_property(targets DIRECTORY "${dir}" PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY "${dir}" PROPERTY SUBDIRECTORIES)
  foreach(subdir IN LISTS subdirs)
    _ebnn_targets_under("${subdir}" more)
    list(APPEND targets ${more})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# ebnn_speed_up_build(): call once, at the end of the top-level CMakeLists.txt.
#  - Test code (targets defined under tests/) builds at -O2 instead of -O3 in
#    Release, and as unity batches (EBNN_UNITY_BUILD_TESTS): it drives the
#    core and plugins, which keep their flags and their one file per object.
#  - Precompiled headers (EBNN_PRECOMPILE_HEADERS, plus Catch2 for the
#    targets that link it): for every target of 3+ files in a sanitizer
#    build (EBNN_SANITIZE), whose code is only tested; turned on in another
#    build, for the test targets only: the Release core and plugins never
#    get them.
function(ebnn_speed_up_build)
  _ebnn_targets_under("${PROJECT_SOURCE_DIR}" targets)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(NOT type MATCHES "^(EXECUTABLE|SHARED_LIBRARY|MODULE_LIBRARY|STATIC_LIBRARY|OBJECT_LIBRARY)$")
      continue()
    endif()
    get_target_property(dir ${target} SOURCE_DIR)
    string(FIND "${dir}/" "${PROJECT_SOURCE_DIR}/tests/" at)
    set(is_test_code OFF)
    if(at EQUAL 0)
      set(is_test_code ON)
    endif()
    if(is_test_code)
      target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-O2>)
      set_target_properties(${target} PROPERTIES UNITY_BUILD ${EBNN_UNITY_BUILD_TESTS} UNITY_BUILD_BATCH_SIZE 8)
    endif()
    if(NOT EBNN_PRECOMPILE_HEADERS OR NOT (is_test_code OR EBNN_SANITIZE))
      continue()
    endif()
    _ebnn_cxx_source_count(${target} n)
    get_target_property(libs ${target} LINK_LIBRARIES)
    # Only targets that see Eigen and nlohmann-json: those of this project's libraries.
    if(n LESS EBNN_PCH_MIN_SOURCES OR NOT (target MATCHES "^ebnn_" OR libs MATCHES "ebnn"))
      continue()
    endif()
    set(headers ${EBNN_PCH_HEADERS})
    if(libs MATCHES "Catch2|ebnn_test_main")
      list(APPEND headers <catch2/catch.hpp>)
    endif()
    target_precompile_headers(${target} PRIVATE ${headers})
  endforeach()
endfunction()
