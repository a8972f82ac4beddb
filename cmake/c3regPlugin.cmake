# c3reg_add_plugin(NAME <name> SOURCES <sources...> [LIBS <libraries...>] [INSTALL])
#
# Builds the loadable module lib c3reg_<name>.so that c3reg's loader finds in a plugin folder (a config's
# plugin_paths:, $C3REG_PLUGIN_PATH, or c3reg's own <prefix>/lib/c3reg/plugins with INSTALL). The module links
# c3reg::core, is compiled as C++17 with hidden symbols (only the entry point C3REG_DEFINE_PLUGIN defines is
# exported), and so carries the same build signature (compiler ABI, Eigen alignment) as the c3reg it was built
# against: a plugin built against another c3reg is refused by the loader with both versions named.
function(c3reg_add_plugin)
  cmake_parse_arguments(P "INSTALL" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT P_NAME OR NOT P_SOURCES)
    message(FATAL_ERROR "c3reg_add_plugin: NAME and SOURCES are required")
  endif()
  add_library(c3reg_${P_NAME} MODULE ${P_SOURCES})
  target_link_libraries(c3reg_${P_NAME} PRIVATE c3reg::core ${P_LIBS})
  target_compile_features(c3reg_${P_NAME} PRIVATE cxx_std_17)
  set_target_properties(c3reg_${P_NAME} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
                                                    VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
  if(P_INSTALL)
    install(TARGETS c3reg_${P_NAME} LIBRARY DESTINATION lib/c3reg/plugins)
  endif()
endfunction()
