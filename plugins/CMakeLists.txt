# Every folder plugins/<kind>/<name>/ with a CMakeLists.txt is one plugin library.
file(GLOB C3REG_PLUGIN_LISTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*/CMakeLists.txt)
foreach(list_file ${C3REG_PLUGIN_LISTS})
  get_filename_component(plugin_dir ${list_file} DIRECTORY)
  add_subdirectory(${plugin_dir})
endforeach()
