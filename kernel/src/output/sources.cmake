target_sources(alula_kernel PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/output/output.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/output_section.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/probes.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/row_file.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/checkpoint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/vtu_series.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/progress.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/output/probe_integrals.cpp)
