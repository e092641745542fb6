# libalula: model, loader, config sections, assembly, solvers, output; and `alula`.
add_subdirectory(config)

# libalula.so: shared by the binary, the tests and the benchmarks, and installed (a
# program may embed the kernel). Plugins never link it: they see the kernel only
# through the host-service table of the ABI.
add_library(alula_kernel SHARED
  src/interrupt.cpp
  src/crash_report.cpp
  src/log.cpp
  src/plugin/loader.cpp
  src/plugin/registry.cpp
  src/run.cpp
  src/thread_count.cpp)
# Each area lists its own sources (so parallel work on them touches separate files).
include(src/model/sources.cmake)
include(src/mesh/sources.cmake)
include(src/analysis/sources.cmake)
include(src/output/sources.cmake)
include(src/conformance/sources.cmake)
include(src/solver/sources.cmake)
include(src/sweep/sources.cmake)
target_include_directories(alula_kernel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(alula_kernel
  PUBLIC alula_config Alula::sdk Eigen3::Eigen spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::ida_shared SUNDIALS::sunnonlinsolnewton_shared SUNDIALS::sunlinsolklu_shared SUNDIALS::nvecserial_shared
          SuiteSparse::KLU ${CMAKE_DL_LIBS} Threads::Threads
  PUBLIC OpenMP::OpenMP_CXX)
target_compile_options(alula_kernel PRIVATE ${ALULA_WARNINGS})
set_target_properties(alula_kernel PROPERTIES OUTPUT_NAME alula VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# Calls between the kernel's own functions bind inside the library (no interposition
# through the PLT): it inlines and calls as a static library would.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(alula_kernel PRIVATE -fno-semantic-interposition)
endif()
install(TARGETS alula_kernel LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# Spectra (Debian libspectra-dev, header-only): the sparse eigen solver's shift-invert
# Lanczos and Arnoldi iterations (src/analysis/sparse_eigen.cpp).
find_package(Spectra 1.0 REQUIRED)
target_link_libraries(alula_kernel PRIVATE Spectra::Spectra)

add_executable(alula app/main.cpp)
target_link_libraries(alula PRIVATE alula_kernel CLI11::CLI11)
# The MPI engine of `alula sweep` (Open MPI from Debian; optional: without it the local
# and job-array engines remain). Only the binary links MPI, never libalula or a plugin.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  target_sources(alula PRIVATE app/mpi_engine.cpp)
  target_link_libraries(alula PRIVATE MPI::MPI_C)
  # The C API from C++: no deprecated MPI C++ bindings (libmpi_cxx).
  target_compile_definitions(alula PRIVATE ALULA_WITH_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
  message(STATUS "alula sweep: MPI engine (${MPI_C_LIBRARIES})")
else()
  message(STATUS "alula sweep: no MPI found, local and job-array engines only")
endif()
target_compile_options(alula PRIVATE ${ALULA_WARNINGS})
# bin/ next to plugins/ in the build tree: the loader looks in <exe>/../plugins.
set_target_properties(alula PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS alula RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
