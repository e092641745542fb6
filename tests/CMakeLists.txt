# Tests: GoogleTest under CTest, labelled unit, conformance, validation.
include(GoogleTest)
# The sanitizer build compiles the tests and their plugins at -O0 (the kernel and the
# config library under test stay at -O1): half the compile time of -O1 with the
# sanitizers, and the tests' own code is not where they spend their time.
if(ALULA_SANITIZE)
  add_compile_options(-O0)
endif()
add_subdirectory(plugins)

set(ALULA_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)

# CTest runs tests side by side (-j nproc): each gets one assembly thread so they do not
# oversubscribe the cores (test_parallel_assembly sets its own counts). The long runs
# labelled "full" run alone with every core.
set(ALULA_TEST_ENV ENVIRONMENT OMP_NUM_THREADS=1)

# Every tests/unit/test_*.cpp and plugins/<name>/tests/test_*.cpp is its own executable.
# test_config_* exercise the config library alone (the fuzzer's view); the others may
# use the kernel and tests/support. The sanitizer build leaves the plugins' tests out
# (ALULA_PLUGIN_TESTS=OFF, .ci/build-san): they would run the Release plugins it copies.
file(GLOB _unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.cpp)
if(ALULA_PLUGIN_TESTS)
  file(GLOB _plugin_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/plugins/*/tests/test_*.cpp)
  list(APPEND _unit_tests ${_plugin_tests})
endif()
foreach(_src ${_unit_tests})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_compile_options(${_name} PRIVATE ${ALULA_WARNINGS})
  if(_name MATCHES "^test_config_")
    target_link_libraries(${_name} PRIVATE alula_config GTest::gtest_main)
  else()
    target_link_libraries(${_name} PRIVATE alula_kernel GTest::gtest_main)
    target_include_directories(${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  endif()
  target_compile_definitions(${_name} PRIVATE
    ALULA_TEST_PLUGIN_DIR="${ALULA_TEST_PLUGIN_DIR}"
    ALULA_PLUGIN_BUILD_DIR="${ALULA_PLUGIN_OUTPUT_DIR}"
    ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${_name} PROPERTIES LABELS unit ${ALULA_TEST_ENV} DISCOVERY_TIMEOUT 60)
  list(APPEND _test_executables ${_name})
endforeach()

# Tests load plugins at run time: build every plugin (and the test plugins) first.
get_property(_all_plugins GLOBAL PROPERTY ALULA_PLUGIN_TARGETS)
add_custom_target(alula_all_plugins DEPENDS ${_all_plugins} test_not_a_plugin)
foreach(_t ${_test_executables})
  add_dependencies(${_t} alula_all_plugins)
endforeach()

# Command-line tests: each runs the `alula` binary as a user does (tests/support/
# run_alula.hpp), with the test plugins and the source tree known to it.
#   alula_cli_test(NAME SOURCE LABELS labels... [DEFINITIONS defs...]
#                  [TEST_PROPERTIES name value...])
function(alula_cli_test name source)
  cmake_parse_arguments(ARG "" "" "LABELS;DEFINITIONS;TEST_PROPERTIES" ${ARGN})
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${ALULA_WARNINGS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    ALULA_BIN="$<TARGET_FILE:alula>"
    ALULA_TEST_PLUGIN_DIR="${ALULA_TEST_PLUGIN_DIR}"
    ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    ${ARG_DEFINITIONS})
  add_dependencies(${name} alula alula_all_plugins)
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" ${ALULA_TEST_ENV}
    ${ARG_TEST_PROPERTIES} DISCOVERY_TIMEOUT 60)
  # Every unit CLI test is in alula_unit_tests (the sanitizer build's target) by itself.
  if("unit" IN_LIST ARG_LABELS)
    set_property(GLOBAL APPEND PROPERTY ALULA_CLI_UNIT_TESTS ${name})
  endif()
endfunction()

alula_cli_test(test_cli cli/test_cli.cpp LABELS unit)
# Run-time faults: full disk, signals, the watchdogs, the output volume, reruns.
alula_cli_test(test_cli_reliability cli/test_cli_reliability.cpp LABELS unit)
# Checkpoints and resume through `alula run` (SIGTERM, SIGKILL, the restarted run).
alula_cli_test(test_checkpoints cli/test_checkpoints.cpp LABELS unit)
# The soak test: memory and open files over 1e5 steps (labels soak and full: not in CI).
alula_cli_test(test_soak cli/test_soak.cpp LABELS soak full)
# The command line against hostile and careless input (issue 19): deep, broken or
# non-UTF-8 values, huge files and meshes, out-of-range options, and plugins that crash
# the process; each case ends with one clear line, never a bare crash.
alula_cli_test(test_cli_hostile cli/test_cli_hostile.cpp LABELS unit
  DEFINITIONS ALULA_HOSTILE_PLUGIN_DIR="${CMAKE_BINARY_DIR}/hostile_plugins")
# The conformance harness itself, on the example and on test plugins that each break
# one rule.
# Its test plugins crash their child on purpose and the harness must see the signal:
# under AddressSanitizer (ALULA_SANITIZE) the child keeps the default SIGSEGV action.
set(_conformance_props)
if(ALULA_SANITIZE)
  set(_conformance_props ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::handle_segv=0")
endif()
alula_cli_test(test_conformance cli/test_conformance.cpp LABELS unit
  TEST_PROPERTIES ${_conformance_props})
# The SDK as a third party meets it: declarations, precedence, internal unknowns, the
# type reference (issue 20).
alula_cli_test(test_cli_sdk cli/test_cli_sdk.cpp LABELS unit)
# Parameter studies: the local, MPI and job-array engines of `alula sweep` (issue 21).
# The MPI case runs when alula was built with MPI (kernel/CMakeLists.txt finds it the
# same way) and mpirun is there.
find_package(MPI COMPONENTS C QUIET)
find_program(ALULA_MPIRUN mpirun)
set(_mpirun "")
# Not under the sanitizers: Open MPI's own allocations at MPI_Init are leaks to LSan.
if(MPI_C_FOUND AND ALULA_MPIRUN AND NOT ALULA_SANITIZE)
  set(_mpirun "${ALULA_MPIRUN}")
endif()
alula_cli_test(test_sweep cli/test_sweep.cpp LABELS unit
  DEFINITIONS ALULA_MPIRUN="${_mpirun}")

# What `ctest -L "unit|conformance"` needs, without the validation tests (the sanitizer
# build, .ci/sanitize, builds this target only).
add_custom_target(alula_unit_tests)
get_property(_cli_unit_tests GLOBAL PROPERTY ALULA_CLI_UNIT_TESTS)
add_dependencies(alula_unit_tests ${_test_executables} ${_cli_unit_tests} alula
  alula_all_plugins)

# Conformance: the same harness third parties run, on every in-tree plugin (one test
# each; the test_* plugins break rules on purpose and are exercised above).
foreach(_p ${_all_plugins})
  if(NOT _p MATCHES "^test_")
    add_test(NAME conformance.${_p} COMMAND alula conformance $<TARGET_FILE:${_p}>)
    set_tests_properties(conformance.${_p} PROPERTIES LABELS conformance ${ALULA_TEST_ENV})
  endif()
endforeach()
# The coupling's checks evaluate it with an aerodynamic model and a mapper created for
# it from the search path: the analytic test model linear_aero (exact Jacobian) first.
set_tests_properties(conformance.aero_coupling PROPERTIES ENVIRONMENT
  "OMP_NUM_THREADS=1;ALULA_PLUGIN_PATH=${ALULA_TEST_PLUGIN_DIR}")

# Every config under configs/ runs through `alula run`, except those a validation test
# already runs as they are (with no --set, or only --set to their own values) and
# compares with a published or analytic value: running them twice would double the
# cost, and the exit code alone shows nothing the comparison does not.
# The fine meshes among them are checked by test_*_full.cpp (label "full"): CI runs the
# coarse variants, `ctest -L full` the rest.
set(ALULA_CONFIGS_RUN_BY_TESTS
  # test_uvlm_validation.cpp, test_uvlm_full.cpp
  uvlm.steady_ar4 uvlm.steady_ar8 uvlm.steady_ar12 uvlm.steady_ar20
  uvlm.sudden_start_ar4 uvlm.sudden_start_ar8 uvlm.sudden_start_ar12
  uvlm.sudden_start_ar20 uvlm.galilean_still uvlm.galilean_flying uvlm.plunge_k01
  uvlm.plunge_k02 uvlm.plunge_k05 uvlm.steady_ar100 uvlm.sudden_start_ar100
  # test_flutter.cpp, test_flutter_full.cpp (speed and scheme by --set)
  uvlm.flutter_mu20 uvlm.flutter_mu5
  # test_beams.cpp
  beams.cantilever_eigen beams.cantilever_linear beams.cantilever_torsion beams.rigid_spin
  # test_eigen.cpp
  eigen.beck_column_32x1 eigen.cantilever_8x1 eigen.cantilever_8x1_free_vibration
  eigen.cantilever_8x1_jointed
  eigen.prestressed_strip_32x1 sze2004.sze36_40x40_modes
  # test_flap_plate.cpp, test_flap_plate_full.cpp
  flap_plate.case4_5hz flap_plate.case4_30hz flap_plate.case4_5hz_16x6
  flap_plate.case4_30hz_16x6
  # test_mav_wing.cpp
  mav_wing.structure_drag mav_wing.structure_eigen
  # test_hover.cpp (coarse variants; the default runs are minutes per cycle)
  mav_wing.hover_uvlm mav_wing.hover_rigid
  # test_mechanisms.cpp, test_mechanisms_spatial.cpp, test_energy_probes.cpp,
  # test_path_following.cpp
  mechanisms.double_pendulum mechanisms.driven_spin_up mechanisms.flipping_body
  mechanisms.four_bar mechanisms.pendulum mechanisms.snap_through_truss
  mechanisms.spring_chain_static mechanisms.spring_mass_damper
  # test_shells.cpp
  shells.pinched_cylinder shells.pinched_hemisphere shells.scordelis_lo_roof
  shells.thick_cantilever_16x1 shells.thin_cantilever_8x1
  sze2004.sze31_16x1 sze2004.sze31_8x1 sze2004.sze31_beam8 sze2004.sze31_16x1_gmsh
  sze2004.sze32_16x1 sze2004.sze32_8x1 sze2004.sze32_beam8
  # test_sze2004_paths.cpp, test_sze2004_meshes_full.cpp
  sze2004.sze33_6x30 sze2004.sze33_10x80 sze2004.sze35_16x24 sze2004.sze35_24x36
  sze2004.sze36_40x40 sze2004.sze36_48x48 sze2004.sze36_40x40_displacement)
file(GLOB_RECURSE _configs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/configs/*.json)
foreach(_cfg ${_configs})
  file(RELATIVE_PATH _rel ${CMAKE_SOURCE_DIR}/configs ${_cfg})
  string(REPLACE "/" "." _tname ${_rel})
  string(REPLACE ".json" "" _tname ${_tname})
  # Sweep files are not configs: test_sweep runs them through `alula sweep`.
  if(_tname IN_LIST ALULA_CONFIGS_RUN_BY_TESTS OR _rel MATCHES "\\.sweep\\.json$")
    continue()
  endif()
  add_test(NAME config.${_tname}
    COMMAND alula run ${_cfg} -o ${CMAKE_BINARY_DIR}/test_output/${_tname})
  set_tests_properties(config.${_tname} PROPERTIES LABELS validation ${ALULA_TEST_ENV})
endforeach()

# Validation: published or analytic results of configs run through `alula run`.
# test_*_full.cpp hold the checks of the long runs: label "full" only (not "validation",
# which CI runs), one at a time.
file(GLOB _validation_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/test_*.cpp)
foreach(_src ${_validation_tests})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_compile_options(${_name} PRIVATE ${ALULA_WARNINGS})
  target_include_directories(${_name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(${_name} PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${_name} PRIVATE
    ALULA_BIN="$<TARGET_FILE:alula>"
    ALULA_TEST_PLUGIN_DIR="${ALULA_TEST_PLUGIN_DIR}"
    ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${_name} alula alula_all_plugins)
  if(_name MATCHES "_full$")
    gtest_discover_tests(${_name} PROPERTIES LABELS full RUN_SERIAL TRUE TIMEOUT 14400
      DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${_name} PROPERTIES LABELS validation ${ALULA_TEST_ENV}
      DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# A plugin author's path with only an installed Alula (docs/plugin_guide.md): install
# into a fresh prefix, build examples/third_party against it, conformance, its configs
# and tests. Budget: about 3 minutes on two cores (two plugins compiled once, one again
# from the build tree), ccache when the build uses it.
# Not in the sanitizer build: it installs and builds against the Release tree.
if(NOT ALULA_SANITIZE)
get_property(_launcher TARGET alula PROPERTY CXX_COMPILER_LAUNCHER)
add_test(NAME sdk.third_party
  COMMAND ${CMAKE_COMMAND} -DALULA_BUILD=${CMAKE_BINARY_DIR} -DSOURCE=${CMAKE_SOURCE_DIR}
          -DWORK=${CMAKE_BINARY_DIR}/sdk_third_party -DLAUNCHER=${_launcher} -DJOBS=2
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk/third_party.cmake)
set_tests_properties(sdk.third_party PROPERTIES LABELS "unit;sdk" TIMEOUT 900
  RUN_SERIAL TRUE)
endif()
