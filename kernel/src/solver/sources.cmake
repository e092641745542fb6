target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/quaternion.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/dof_map.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/assembler.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/parallel_choice.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/sparse_lu.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/kinematic_elimination.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/condensed_lu.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/ida_linear_solver.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/state_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/initial_conditions.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/solver/aged_newton.cpp)
