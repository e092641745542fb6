target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sweep/sweep_spec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sweep/sweep_run.cpp)
