# Test plugins live in their own directory, off the default search path.
set(TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)
alula_add_plugin(test_recording SOURCES recording.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
alula_add_plugin(test_throwing SOURCES throwing.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
alula_add_plugin(test_node_chain SOURCES node_chain.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
foreach(bad BAD_MAJOR BAD_SIZES BAD_REAL)
  string(TOLOWER ${bad} lower)
  alula_add_plugin(test_${lower} SOURCES bad_manifest.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
  target_compile_definitions(test_${lower} PRIVATE ${bad})
endforeach()
add_library(test_not_a_plugin MODULE not_a_plugin.cpp)
set_target_properties(test_not_a_plugin PROPERTIES PREFIX "lib" OUTPUT_NAME "alula_test_not_a_plugin"
  LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR})
# Conformance-harness targets: each breaks one rule the harness must catch.
alula_add_plugin(test_wrong_jacobian SOURCES wrong_jacobian.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
alula_add_plugin(test_non_objective SOURCES non_objective.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
alula_add_plugin(test_segfault SOURCES segfault.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Raises a signal at a given time (test_cli_reliability: what a killed run keeps).
alula_add_plugin(test_signal_at SOURCES signal_at.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Fails recoverably beyond a load parameter: the static watchdog (test_cli_reliability).
alula_add_plugin(test_give_way SOURCES give_way.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
alula_add_plugin(test_nan_residual SOURCES nan_residual.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Reports the OpenMP team size its hook sees (test_parallel_assembly: a serial pass is
# serial for the plugins' own regions too).
alula_add_plugin(test_thread_probe SOURCES thread_probe.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
target_link_libraries(test_thread_probe PRIVATE OpenMP::OpenMP_CXX)
# A spring whose Jacobian is deliberately scaled (declared approximate): Newton converges
# linearly, so the static residual tolerance, not the increment test, ends it.
alula_add_plugin(test_scaled_jacobian SOURCES scaled_jacobian.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Host services report the evaluation's own state at every hook (test_host_iterate).
alula_add_plugin(test_host_iterate SOURCES host_iterate.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# ABI 1.1 events: names event times and counts the calls (test_events.cpp).
alula_add_plugin(test_event_counter SOURCES event_counter.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# A plugin of ABI 1.0 (minor 0) with poison after its function table (test_abi_minors.cpp).
alula_add_plugin(test_abi_minor0 SOURCES abi_minor0.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# A mapper of ABI 1.1 (minor 1, no mapper_order) with poison after its table.
alula_add_plugin(test_abi_minor1 SOURCES abi_minor1.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# An analytic aerodynamic model (aero_coupling tests, aero-model conformance checks) and
# its deliberately broken variants (one type each in the same plugin).
alula_add_plugin(test_linear_aero SOURCES linear_aero.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Mappers that each break one rule of the mapper checks (test_conformance.cpp).
alula_add_plugin(test_broken_mappers SOURCES broken_mappers.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Hostile plugins that crash the loading process (test_cli_hostile): each in its own
# directory under hostile_plugins/, never on the search path of the other tests (a
# `plugins` listing there would die of them).
set(HOSTILE_PLUGIN_DIR ${CMAKE_BINARY_DIR}/hostile_plugins)
alula_add_plugin(test_hostile_data_entry SOURCES hostile_data_entry.cpp
  OUTPUT_DIR ${HOSTILE_PLUGIN_DIR}/data_entry)
alula_add_plugin(test_hostile_abort_on_load SOURCES hostile_abort_on_load.cpp
  OUTPUT_DIR ${HOSTILE_PLUGIN_DIR}/abort_on_load)
alula_add_plugin(test_hostile_crash_in_create SOURCES hostile_crash_in_create.cpp
  OUTPUT_DIR ${HOSTILE_PLUGIN_DIR}/crash_in_create)
# Declarations the loader refuses for every command (test_cli_sdk), one per build.
foreach(bad BAD_PARAM_NAME DUPLICATE_PARAM BAD_TYPE_NAME)
  string(TOLOWER ${bad} lower)
  alula_add_plugin(test_${lower} SOURCES bad_declarations.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR}/declarations)
  target_compile_definitions(test_${lower} PRIVATE ${bad})
endforeach()
# A differential internal unknown with an analytic history (initial_internal, probes of
# internal unknowns), and the same type without internal_class (test_cli_sdk).
alula_add_plugin(test_first_order_lag SOURCES first_order_lag.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
# Conformance: equations that pass every pointwise check but that IDA cannot integrate
# (smoke_ida), a dashpot declared algebraic (algebraic_rates), and a small wrong block
# beside a stiff one (the per-block jacobian normalisation); test_conformance.cpp.
alula_add_plugin(test_conformance_bugs SOURCES conformance_bugs.cpp OUTPUT_DIR ${TEST_PLUGIN_DIR})
