# Benchmarks (google-benchmark, Debian's libbenchmark-dev): -DALULA_BUILD_BENCH=ON, then
# run build/bench/bench_<name>. Figures go into the closing notes and docs, never into
# test assertions.
find_package(benchmark REQUIRED)

function(alula_add_bench name) # plugins the benchmark loads follow
  add_executable(bench_${name} bench_${name}.cpp)
  target_link_libraries(bench_${name} PRIVATE alula_kernel benchmark::benchmark)
  target_include_directories(bench_${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(bench_${name} PRIVATE
    ALULA_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins"
    ALULA_PLUGIN_BUILD_DIR="${ALULA_PLUGIN_OUTPUT_DIR}"
    ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(bench_${name} PRIVATE ${ALULA_WARNINGS})
  add_dependencies(bench_${name} ${ARGN})
endfunction()

alula_add_bench(shell4 shell4)
# beam3 built a second time without its hand-organised Jacobian: the SDK's generic AD
# of the same residual_t, for the cost comparison of docs/sdk.md.
alula_add_plugin(beam3_sdk_ad SOURCES ${CMAKE_SOURCE_DIR}/plugins/beam3/beam3.cpp
  OUTPUT_DIR ${CMAKE_BINARY_DIR}/test_plugins)
target_compile_definitions(beam3_sdk_ad PRIVATE ALULA_BEAM3_SDK_AD)
alula_add_bench(beam3 beam3 beam3_sdk_ad)
# Sze 3.6 48x48 (configs/sze2004/sze36_40x40.json, overridden): shell4, its supports
# and symmetry planes (total_joint) and the pinch (nodal_force); the assembler and the
# CondensedLU are kernel internals, linked as the unit tests link them.
alula_add_bench(assembly shell4 total_joint nodal_force)
# The Biot-Savart kernels compiled in (as in the plugin), and uvlm loaded for the cost
# of a loads evaluation and a wake advance.
alula_add_bench(biot_savart uvlm)
target_sources(bench_biot_savart PRIVATE ${CMAKE_SOURCE_DIR}/plugins/uvlm/biot_savart.cpp)
target_link_libraries(bench_biot_savart PRIVATE OpenMP::OpenMP_CXX)
# The mappers' operators compiled in from their plugin headers (nanoflann, Eigen).
find_package(nanoflann REQUIRED)
alula_add_bench(mappers mls_rbf nearest rbf_global)
target_link_libraries(bench_mappers PRIVATE nanoflann::nanoflann)
