# The conformance harness (docs/conformance.md): parent, child, process runner, report
# (lines and files), states, fixture (with companions), finite differences, the
# aero-model and mapper hook calls, the harness's lumped body, and the checks by family.
target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/harness.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/child.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/process.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/report.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/report_files.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/states.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/fixture.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/finite_diff.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_params.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_jacobian.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_physics.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_hooks.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/lumped_body.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_smoke.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/aero_calls.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_aero.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/mapper_clouds.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/mapper_built.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_mapper.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/conformance/checks_mapper_quality.cpp)
