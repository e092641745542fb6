# find_package(Alula) for third-party plugin authors.
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
include("${CMAKE_CURRENT_LIST_DIR}/AlulaTargets.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/AlulaPlugin.cmake")
