# ebnn_add_subdirectories(): add every direct subfolder that has a
# CMakeLists.txt, in name order, so a new plugin or test area is one folder.
macro(ebnn_add_subdirectories)
  file(GLOB _ebnn_children RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" CONFIGURE_DEPENDS
       "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
  list(SORT _ebnn_children)
  foreach(_ebnn_child IN LISTS _ebnn_children)
    get_filename_component(_ebnn_dir "${_ebnn_child}" DIRECTORY)
    add_subdirectory("${_ebnn_dir}")
  endforeach()
endmacro()
