# alula_add_plugin(<name> SOURCES <files...> [OUTPUT_DIR <dir>])
# Builds libalula_<name>.so against the Alula SDK only: hidden visibility (only the
# entry point is exported), -Wl,--no-undefined so a missing symbol fails at link time.
function(alula_add_plugin name)
  cmake_parse_arguments(P "" "OUTPUT_DIR" "SOURCES" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  set_property(GLOBAL APPEND PROPERTY ALULA_PLUGIN_TARGETS ${name})
  target_link_libraries(${name} PRIVATE Alula::sdk)
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME "alula_${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${name} PRIVATE "LINKER:--no-undefined")
  if(DEFINED ALULA_WARNINGS)
    target_compile_options(${name} PRIVATE ${ALULA_WARNINGS})
  endif()
  if(P_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${P_OUTPUT_DIR}")
  elseif(DEFINED ALULA_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ALULA_PLUGIN_OUTPUT_DIR}")
  endif()
  if(DEFINED ALULA_PLUGIN_INSTALL_DIR AND NOT P_OUTPUT_DIR)
    install(TARGETS ${name} LIBRARY DESTINATION ${ALULA_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
