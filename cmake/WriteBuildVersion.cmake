# Run at build time (cmake -P) by ebnn_build_version(): writes a header with
# the version of the code being built, "<project version>+<git describe>",
# e.g. "0.1.0+g8259cb1a2b3c" or "0.1.0+g8259cb1a2b3c.dirty" for a tree with
# uncommitted changes; just "<project version>" outside a git checkout. The
# header is rewritten only when the text changes, so a build without a new
# commit recompiles nothing.
#   -DSOURCE_DIR=  -DBASE_VERSION=  -DOUTPUT=  -DNAMESPACE=  -DNAME=
set(version "${BASE_VERSION}")
find_program(GIT_EXECUTABLE git)
if(GIT_EXECUTABLE)
  # --no-optional-locks: a build must not take the index lock of a checkout
  # in which someone is committing.
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" --no-optional-locks describe --always --dirty=.dirty --abbrev=12
    WORKING_DIRECTORY "${SOURCE_DIR}"
    OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE status ERROR_QUIET)
  if(status EQUAL 0 AND describe)
    if(describe MATCHES "^[0-9a-f]+(\\.dirty)?$")
      set(describe "g${describe}")  # a bare hash, as git describe writes it after tags: g<hash>
    endif()
    set(version "${BASE_VERSION}+${describe}")
  endif()
endif()
file(CONFIGURE OUTPUT "${OUTPUT}" CONTENT
"#pragma once
// Generated at build time by WriteBuildVersion.cmake; do not edit.
namespace ${NAMESPACE} {
inline constexpr const char* ${NAME} = \"${version}\";
}
" @ONLY)
