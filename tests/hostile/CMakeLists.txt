# Hostile inputs (issue: hardening): each case runs a real program (`ebnn`,
# `ebnn-cup`) on bad input and asserts its exit code, its message (file and
# JSON path) and that nothing was written or changed. One file per area; a
# new file in this folder is picked up without editing this list.
file(GLOB EBNN_HOSTILE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
ebnn_add_test(NAME test_hostile SOURCES hostile.cpp ${EBNN_HOSTILE_SOURCES})
foreach(dep ebnn ebnn-cup ebnn_test_plugins ebnn-mlp ebnn-nearest ebnn-simworld ebnn-xavier)
  if(TARGET ${dep})
    add_dependencies(test_hostile ${dep})
  endif()
endforeach()
