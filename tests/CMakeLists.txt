# Tests: GoogleTest under CTest, labelled unit, conformance, validation.
include(GoogleTest)
add_subdirectory(plugins)

set(ALULA_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)

# Every tests/unit/test_*.cpp is its own executable. test_config_* exercise the config
# library alone (the fuzzer's view); the others may use the kernel.
file(GLOB _unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
foreach(_src ${_unit_tests})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_compile_options(${_name} PRIVATE ${ALULA_WARNINGS})
  if(_name MATCHES "^test_config_")
    target_link_libraries(${_name} PRIVATE alula_config GTest::gtest_main)
  else()
    target_link_libraries(${_name} PRIVATE alula_kernel GTest::gtest_main)
  endif()
  target_compile_definitions(${_name} PRIVATE
    ALULA_TEST_PLUGIN_DIR="${ALULA_TEST_PLUGIN_DIR}"
    ALULA_PLUGIN_BUILD_DIR="${ALULA_PLUGIN_OUTPUT_DIR}"
    ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${_name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()
add_dependencies(test_boundary test_recording test_throwing test_bad_major test_bad_sizes
  test_bad_real test_not_a_plugin example)

# Command-line tests: run the `alula` binary as a user does.
add_executable(test_cli cli/test_cli.cpp)
target_compile_options(test_cli PRIVATE ${ALULA_WARNINGS})
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE
  ALULA_BIN="$<TARGET_FILE:alula>"
  ALULA_TEST_PLUGIN_DIR="${ALULA_TEST_PLUGIN_DIR}"
  ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_cli alula example test_recording test_throwing test_bad_major
  test_bad_sizes test_bad_real test_not_a_plugin)
gtest_discover_tests(test_cli PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Conformance: the same harness third parties run, on every in-tree plugin.
add_test(NAME conformance.all_plugins COMMAND alula conformance)
set_tests_properties(conformance.all_plugins PROPERTIES LABELS conformance)

# Every config under configs/ runs through `alula run`.
file(GLOB_RECURSE _configs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/*.json)
foreach(_cfg ${_configs})
  file(RELATIVE_PATH _rel ${CMAKE_SOURCE_DIR}/configs ${_cfg})
  string(REPLACE "/" "." _tname ${_rel})
  string(REPLACE ".json" "" _tname ${_tname})
  add_test(NAME config.${_tname}
    COMMAND alula run ${_cfg} -o ${CMAKE_BINARY_DIR}/test_output/${_tname})
  set_tests_properties(config.${_tname} PROPERTIES LABELS validation)
endforeach()
