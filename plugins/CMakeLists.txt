# In-tree plugins: one folder per plugin, each built against the SDK alone
# (alula_add_plugin), each with its README, parameters and tests.
file(GLOB _plugin_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(_d ${_plugin_dirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
