# The public, header-only C++ SDK over the plain-C boundary (include/alula/abi.h), and
# the CMake package third-party plugin authors use: find_package(Alula) gives Alula::sdk
# and alula_add_plugin(), from an install prefix or from this build tree.
add_library(alula_sdk INTERFACE)
add_library(Alula::sdk ALIAS alula_sdk)
set_target_properties(alula_sdk PROPERTIES EXPORT_NAME sdk)
target_include_directories(alula_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(alula_sdk INTERFACE Eigen3::Eigen)
target_compile_features(alula_sdk INTERFACE cxx_std_20)

# alula_add_plugin(name SOURCES ...): a plugin shared object built against the SDK
# alone, hidden visibility, no undefined symbols, named libalula_<name>.so.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/AlulaPlugin.cmake)

# ---------------------------------------------------------------- the package
include(CMakePackageConfigHelpers)
set(_pkg_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Alula)
# Semantic versioning of the SDK (docs/sdk.md, Versioning): a package satisfies a
# request of the same major version (find_package(Alula 0.1) takes 0.1.x).
write_basic_package_version_file(${CMAKE_BINARY_DIR}/AlulaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)

# Install tree: headers, the exported target, the config files; plugins go to
# lib/alula/plugins, which bin/alula searches.
set(ALULA_PACKAGE_PLUGIN_DIR ${ALULA_PLUGIN_INSTALL_DIR})
set(ALULA_PACKAGE_BINDIR ${CMAKE_INSTALL_BINDIR})
configure_package_config_file(cmake/AlulaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/install/AlulaConfig.cmake
  INSTALL_DESTINATION ${_pkg_dir}
  PATH_VARS ALULA_PACKAGE_PLUGIN_DIR ALULA_PACKAGE_BINDIR)
install(DIRECTORY include/alula DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS alula_sdk EXPORT AlulaTargets)
install(EXPORT AlulaTargets NAMESPACE Alula:: DESTINATION ${_pkg_dir})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/AlulaConfig.cmake
  ${CMAKE_BINARY_DIR}/AlulaConfigVersion.cmake cmake/AlulaPlugin.cmake
  DESTINATION ${_pkg_dir})

# Build tree: -DAlula_DIR=<this build> (or CMAKE_PREFIX_PATH) uses the SDK headers of
# the source tree and installs plugins into build/lib/alula/plugins, which build/bin/alula
# searches.
set(ALULA_PACKAGE_PLUGIN_DIR ${ALULA_PLUGIN_OUTPUT_DIR})
set(ALULA_PACKAGE_BINDIR ${CMAKE_BINARY_DIR}/bin)
configure_package_config_file(cmake/AlulaConfig.cmake.in ${CMAKE_BINARY_DIR}/AlulaConfig.cmake
  INSTALL_DESTINATION ${CMAKE_BINARY_DIR} INSTALL_PREFIX ${CMAKE_BINARY_DIR}
  PATH_VARS ALULA_PACKAGE_PLUGIN_DIR ALULA_PACKAGE_BINDIR)
export(EXPORT AlulaTargets NAMESPACE Alula:: FILE ${CMAKE_BINARY_DIR}/AlulaTargets.cmake)
configure_file(cmake/AlulaPlugin.cmake ${CMAKE_BINARY_DIR}/AlulaPlugin.cmake COPYONLY)

# pkg-config: the SDK's flags and the plugin directory (pkg-config --variable=plugindir
# alula).
file(STRINGS include/alula/abi.h _abi REGEX "#define ALULA_ABI_(MAJOR|MINOR) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*" "\\1.\\2" ALULA_ABI_TEXT "${_abi}")
# Relocatable: the prefix is found from the .pc file's own place (cmake --install
# --prefix anywhere).
file(RELATIVE_PATH ALULA_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" ALULA_PC_TO_PREFIX "${ALULA_PC_TO_PREFIX}")
configure_file(cmake/alula.pc.in ${CMAKE_CURRENT_BINARY_DIR}/alula.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/alula.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

add_subdirectory(examples)
