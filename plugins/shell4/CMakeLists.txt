alula_add_plugin(shell4 SOURCES shell4.cpp shell_geometry.cpp shell_material.cpp
                 shell_inertia.cpp)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_definitions(shell4 PRIVATE "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()
