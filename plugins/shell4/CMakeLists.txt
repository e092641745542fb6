alula_add_plugin(shell4 SOURCES shell4.cpp shell_geometry.cpp shell_material.cpp
                 shell_inertia.cpp)
# GCC leaves Eigen's small fixed-size kernels (the 12-entry gradient of every dual
# operation in the geometric stiffness) as out-of-line calls: 35% of the Jacobian's
# time in copies. Forcing Eigen's EIGEN_STRONG_INLINE to always_inline in this plugin
# took bench_shell4's Jacobian (eas_ans) from 165 to 65 us CPU; compile +25%.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_definitions(shell4
    PRIVATE "EIGEN_STRONG_INLINE=inline __attribute__((always_inline))")
endif()
