target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/check.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/check_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/static_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/static_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/eigen_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/eigen_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/dynamic_analysis.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/dynamic_settings.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/error_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/event_schedule.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/analysis/recorder.cpp)
