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
option(ALULA_BUILD_BENCH "Build the benchmarks" OFF)

set(ALULA_WARNINGS -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ at -O2 (a false
# positive, GCC bug 105329, fixed in GCC 13); it says nothing about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND ALULA_WARNINGS -Wno-restrict)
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
add_subdirectory(plugins)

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
