# alula_add_plugin(<name> SOURCES <files...> [OUTPUT_DIR <dir>] [NO_INSTALL])
# Builds libalula_<name>.so against the Alula SDK only: hidden visibility (only the
# entry point is exported), -Wl,--no-undefined so a missing symbol fails at link time,
# RPATH $ORIGIN (a library shipped beside the plugin is found), and an install rule
# into the plugin directory of the Alula it was configured against
# (ALULA_PLUGIN_INSTALL_DIR), where `alula` finds it without a path in the config.
if(NOT DEFINED ALULA_PLUGIN_INSTALL_DIR AND DEFINED ALULA_PACKAGE_PLUGIN_DIR)
  set(ALULA_PLUGIN_INSTALL_DIR "${ALULA_PACKAGE_PLUGIN_DIR}" CACHE PATH
      "Where alula_add_plugin installs plugins (the Alula package's plugin directory)")
endif()

function(alula_add_plugin name)
  cmake_parse_arguments(P "NO_INSTALL" "OUTPUT_DIR" "SOURCES" ${ARGN})
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "alula_add_plugin(${name}): a plugin name is [a-z][a-z0-9_]* "
                        "(it becomes libalula_${name}.so and the name in a config)")
  endif()
  if(NOT P_SOURCES)
    message(FATAL_ERROR "alula_add_plugin(${name}): no SOURCES")
  endif()
  add_library(${name} MODULE ${P_SOURCES})
  set_property(GLOBAL APPEND PROPERTY ALULA_PLUGIN_TARGETS ${name})
  target_link_libraries(${name} PRIVATE Alula::sdk)
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    OUTPUT_NAME "alula_${name}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    BUILD_RPATH "$ORIGIN"
    INSTALL_RPATH "$ORIGIN")
  # Sanitized builds (ALULA_SANITIZE) leave the sanitizer runtime's symbols to the
  # executable that loads the plugin, so --no-undefined cannot hold there.
  if(NOT ALULA_SANITIZE)
    target_link_options(${name} PRIVATE "LINKER:--no-undefined")
  endif()
  if(DEFINED ALULA_WARNINGS)
    target_compile_options(${name} PRIVATE ${ALULA_WARNINGS})
  endif()
  # GCC leaves Eigen's small fixed-size kernels (the gradient of every dual-number
  # operation) as out-of-line calls; forcing Eigen's EIGEN_STRONG_INLINE to
  # always_inline keeps them inline. Measured: shell4's Jacobian 70 -> 27 us per
  # element (bench_shell4 JacobianIntoBlock), beam3's Sze 3.2 run (static, beam3 87%
  # of it) 0.44 -> 0.38 s user, results equal to the bit; compile time +25% (shell4).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_definitions(${name}
      PRIVATE "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
  endif()
  if(P_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${P_OUTPUT_DIR}")
  elseif(DEFINED ALULA_PLUGIN_OUTPUT_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${ALULA_PLUGIN_OUTPUT_DIR}")
  endif()
  if(DEFINED ALULA_PLUGIN_INSTALL_DIR AND NOT P_OUTPUT_DIR AND NOT P_NO_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION "${ALULA_PLUGIN_INSTALL_DIR}")
  endif()
endfunction()
