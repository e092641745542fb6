target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/check_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/static_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/static_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/eigen_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/eigen_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/dense_eigen.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/sparse_eigen.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/sparse_null_space.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/mass_factor.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/column_blocks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/dynamic_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/alpha_dynamic_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/dynamic_reports.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/dynamic_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/error_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/tangent_norm.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/event_schedule.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/recorder.cpp)
# GCC 12 reports -Wuse-after-free inside Eigen's aligned_free as inlined into Spectra's
# UpperHessenbergEigen (a false positive of GCC 12's new warning on inlined
# free/realloc paths); it says nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/sparse_eigen.cpp
    PROPERTIES COMPILE_OPTIONS -Wno-use-after-free)
endif()
