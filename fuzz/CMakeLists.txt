# fuzz_config: libFuzzer over config parsing, overrides and validation (.ci/fuzz,
# docs/testing.md). Needs clang and ALULA_SANITIZE (AddressSanitizer and UBSan make a
# memory error or undefined behaviour a finding; their runtime also provides the
# coverage callbacks the instrumented libraries need in the unit tests).
if(NOT ALULA_SANITIZE)
  message(FATAL_ERROR "ALULA_BUILD_FUZZ needs ALULA_SANITIZE=ON")
endif()

# Coverage feedback from the code the target drives: the config library and the
# kernel (the plugins are not instrumented for coverage).
target_compile_options(alula_config PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(alula_kernel PRIVATE -fsanitize=fuzzer-no-link)

add_executable(fuzz_config fuzz_config.cpp)
target_link_libraries(fuzz_config PRIVATE alula_kernel)
target_compile_options(fuzz_config PRIVATE ${ALULA_WARNINGS} -fsanitize=fuzzer)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer)
target_compile_definitions(fuzz_config PRIVATE ALULA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# In bin/, so the loader's default search path is this tree's lib/alula/plugins.
set_target_properties(fuzz_config PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${CMAKE_BINARY_DIR}/bin)
get_property(_fuzz_plugins GLOBAL PROPERTY ALULA_PLUGIN_TARGETS)
list(FILTER _fuzz_plugins EXCLUDE REGEX "^test_")
add_dependencies(fuzz_config ${_fuzz_plugins})
