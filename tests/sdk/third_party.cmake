# ctest sdk.third_party: what a plugin author with only an installed Alula does
# (docs/plugin_guide.md), on examples/third_party:
#   1. cmake --install the Alula build into a fresh prefix;
#   2. configure the example against that prefix only (find_package(Alula 0.1)), build
#      it, install its plugins (into the prefix's plugin directory, by default);
#   3. `alula plugins` of the prefix finds them with no path anywhere;
#   4. `alula conformance` passes on each installed plugin;
#   5. the example's configs run through the prefix's `alula`, and its own tests pass;
#   6. pkg-config reports the prefix's include and plugin directories;
#   7. the same package from the build tree (-DAlula_DIR=<build>) builds a plugin.
# Arguments: -DALULA_BUILD=<alula build dir> -DSOURCE=<alula source dir> -DWORK=<dir>
#            [-DLAUNCHER=ccache] [-DJOBS=2]
cmake_minimum_required(VERSION 3.25)
if(NOT JOBS)
  set(JOBS 2)
endif()

function(step name)
  string(TIMESTAMP now "%s")
  message(STATUS "sdk.third_party: ${name} (t = ${now})")
endfunction()

# Runs a command; a non-zero exit fails the test with its output.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " cmd "${ARGN}")
    message(FATAL_ERROR "failed (${rc}): ${cmd}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
  set(run_err "${err}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK}/prefix)
set(example ${SOURCE}/examples/third_party)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
# Nothing of the environment may point at the Alula build: only the prefix counts.
set(clean ${CMAKE_COMMAND} -E env --unset=ALULA_PLUGIN_PATH --unset=CMAKE_PREFIX_PATH)

step("install Alula into ${prefix}")
run(${CMAKE_COMMAND} --install ${ALULA_BUILD} --prefix ${prefix})
foreach(f bin/alula lib/libalula.so include/alula/sdk.hpp lib/cmake/Alula/AlulaConfig.cmake
          lib/cmake/Alula/AlulaConfigVersion.cmake lib/pkgconfig/alula.pc
          lib/alula/plugins/libalula_shell4.so)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()

step("configure, build and install the example against the prefix")
run(${clean} ${CMAKE_COMMAND} -S ${example} -B ${WORK}/build -DCMAKE_PREFIX_PATH=${prefix}
    ${launcher})
if(NOT run_out MATCHES "no CMAKE_BUILD_TYPE given; plugins are built Release")
  message(FATAL_ERROR "the package did not default the build type:\n${run_out}")
endif()
run(${CMAKE_COMMAND} --build ${WORK}/build -j ${JOBS})
run(${CMAKE_COMMAND} --install ${WORK}/build)

step("the installed alula finds the example's plugins without a path")
run(${clean} ${prefix}/bin/alula plugins)
foreach(p quasi_steady zener_hinge)
  set(so ${prefix}/lib/alula/plugins/libalula_${p}.so)
  if(NOT EXISTS ${so})
    message(FATAL_ERROR "${so} was not installed into the prefix's plugin directory")
  endif()
  if(NOT run_out MATCHES "${so}")
    message(FATAL_ERROR "`alula plugins` of the prefix does not list ${so}:\n${run_out}")
  endif()
endforeach()

step("conformance on each installed plugin (JUnit report)")
foreach(p quasi_steady zener_hinge)
  run(${clean} ${prefix}/bin/alula conformance ${prefix}/lib/alula/plugins/libalula_${p}.so
      --report ${WORK}/conformance_${p}.xml)
  message(STATUS "${run_out}")
endforeach()

step("the example's configs and tests through the prefix's alula")
file(GLOB configs ${example}/configs/*.json)
foreach(c ${configs})
  get_filename_component(name ${c} NAME_WE)
  run(${clean} ${prefix}/bin/alula run ${c} -o ${WORK}/runs/${name} --threads 1)
endforeach()
run(${clean} ${CMAKE_CTEST_COMMAND} --test-dir ${WORK}/build --output-on-failure)
message(STATUS "${run_out}")

step("pkg-config")
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG)
  run(${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig ${PKG_CONFIG}
      --variable=plugindir alula)
  string(STRIP "${run_out}" plugindir)
  file(REAL_PATH "${plugindir}" plugindir)
  file(REAL_PATH "${prefix}/lib/alula/plugins" want)
  if(NOT plugindir STREQUAL want)
    message(FATAL_ERROR "pkg-config plugindir is ${plugindir}, not ${want}")
  endif()
endif()

step("the package from the build tree")
run(${clean} ${CMAKE_COMMAND} -S ${example} -B ${WORK}/build_tree -DAlula_DIR=${ALULA_BUILD}
    -DALULA_PLUGIN_INSTALL_DIR=${WORK}/build_tree_plugins ${launcher})
run(${CMAKE_COMMAND} --build ${WORK}/build_tree -j ${JOBS} --target zener_hinge)
step("done")
