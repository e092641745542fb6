cmake_minimum_required(VERSION 3.25)
project(alula VERSION 0.1.0 LANGUAGES C CXX)

# One build for kernel, SDK, plugins, tests and benchmarks.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ALULA_BUILD_TESTS "Build the test suite" ON)
option(ALULA_PLUGIN_TESTS "Build the plugins' unit tests (plugins/*/tests)" ON)
option(ALULA_BUILD_BENCH "Build the benchmarks" OFF)
# Checking builds (.ci/sanitize, .ci/fuzz, docs/testing.md): AddressSanitizer and
# UndefinedBehaviorSanitizer on everything built here (a report is fatal), and the
# libFuzzer target fuzz_config (clang only; fuzz/).
option(ALULA_SANITIZE "Build with -fsanitize=address,undefined (reports fatal)" OFF)
option(ALULA_BUILD_FUZZ "Build the libFuzzer target fuzz_config (clang)" OFF)
# The in-tree plugins taken already built from this directory (e.g. a Release tree's
# lib/alula/plugins) instead of compiled here: the sanitizer build copies them, since
# the automatic differentiation of shell4 and beam3 dominates the compile time.
set(ALULA_PREBUILT_PLUGINS "" CACHE PATH
  "Directory of already built in-tree plugins (libalula_<name>.so) to use instead")

set(ALULA_WARNINGS -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ at -O2 (a false
# positive, GCC bug 105329, fixed in GCC 13); it says nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND ALULA_WARNINGS -Wno-restrict)
endif()

if(ALULA_SANITIZE)
  # -O1 with line tables: the stack traces name lines, the build stays quick.
  # -fno-sanitize-recover=all: the first UBSan report ends the process (a finding fails
  # the test that hit it). The frame pointers give ASan its fast unwinder.
  set(ALULA_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
  add_compile_options(${ALULA_SANITIZE_FLAGS} -O1 -gline-tables-only)
  add_link_options(${ALULA_SANITIZE_FLAGS})
endif()
if(ALULA_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ALULA_BUILD_FUZZ needs clang (libFuzzer): "
    "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
endif()

include(GNUInstallDirs)
set(ALULA_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/alula/plugins")

# Dependencies: Debian packages, found by CMake.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
# SuiteSparse's KLU (Debian ships no CMake package for SuiteSparse 5): header + library.
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
add_library(SuiteSparse::KLU UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::KLU PROPERTIES IMPORTED_LOCATION ${KLU_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${KLU_INCLUDE_DIR})
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(muparser REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # parallel assembly (libgomp, with g++)


# Same layout as the install tree: bin/alula finds lib/alula/plugins next to it.
set(ALULA_PLUGIN_OUTPUT_DIR "${CMAKE_BINARY_DIR}/lib/alula/plugins")

add_subdirectory(sdk)
add_subdirectory(kernel)
if(ALULA_PREBUILT_PLUGINS)
  # Each in-tree plugin as an imported module, copied next to bin/ (where the loader
  # and the tests look) by one target; the plugin targets keep their names, so
  # $<TARGET_FILE:shell4> and the dependencies on them work as in a normal build.
  file(GLOB _plugin_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS
    ${CMAKE_SOURCE_DIR}/plugins/*)
  set(_copies)
  set(_names)
  foreach(_d ${_plugin_dirs})
    if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
      get_filename_component(_name ${_d} NAME)
      set(_from ${ALULA_PREBUILT_PLUGINS}/libalula_${_name}.so)
      set(_to ${ALULA_PLUGIN_OUTPUT_DIR}/libalula_${_name}.so)
      if(NOT EXISTS ${_from})
        message(FATAL_ERROR "ALULA_PREBUILT_PLUGINS: ${_from} does not exist")
      endif()
      add_custom_command(OUTPUT ${_to} DEPENDS ${_from}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${ALULA_PLUGIN_OUTPUT_DIR}
        COMMAND ${CMAKE_COMMAND} -E copy ${_from} ${_to})
      list(APPEND _copies ${_to})
      list(APPEND _names ${_name})
    endif()
  endforeach()
  add_custom_target(alula_prebuilt_plugins DEPENDS ${_copies})
  foreach(_name ${_names})
    add_library(${_name} MODULE IMPORTED GLOBAL)
    set_target_properties(${_name} PROPERTIES
      IMPORTED_LOCATION ${ALULA_PLUGIN_OUTPUT_DIR}/libalula_${_name}.so)
    add_dependencies(${_name} alula_prebuilt_plugins)
    set_property(GLOBAL APPEND PROPERTY ALULA_PLUGIN_TARGETS ${_name})
  endforeach()
else()
  add_subdirectory(plugins)
endif()

# What a user runs: the alula binary and every in-tree plugin, without the tests
# (`cmake --build build --target alula_app`, the main job's build, .ci/main).
get_property(_alula_plugins GLOBAL PROPERTY ALULA_PLUGIN_TARGETS)
add_custom_target(alula_app DEPENDS alula ${_alula_plugins})
# docs/reference/types.md from the plugins' declarations (checked by a test).
add_custom_target(alula_type_reference
  COMMAND ${CMAKE_COMMAND} -DALULA=$<TARGET_FILE:alula>
          -DOUT=${CMAKE_SOURCE_DIR}/docs/reference/types.md
          -P ${CMAKE_SOURCE_DIR}/docs/reference/generate.cmake
  DEPENDS alula_app VERBATIM)

if(ALULA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ALULA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ALULA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
