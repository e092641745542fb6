# The public, header-only C++ SDK over the plain-C boundary (include/alula/abi.h).
add_library(alula_sdk INTERFACE)
add_library(Alula::sdk ALIAS alula_sdk)
target_include_directories(alula_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(alula_sdk INTERFACE Eigen3::Eigen)
target_compile_features(alula_sdk INTERFACE cxx_std_20)

# alula_add_plugin(name SOURCES ...): a plugin shared object built against the SDK
# alone, hidden visibility, no undefined symbols, named libalula_<name>.so.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/AlulaPlugin.cmake)

install(DIRECTORY include/alula DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS alula_sdk EXPORT AlulaTargets)
install(EXPORT AlulaTargets NAMESPACE Alula:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Alula)
install(FILES cmake/AlulaConfig.cmake cmake/AlulaPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Alula)

add_subdirectory(examples)
