alula_add_plugin(uvlm SOURCES uvlm.cpp biot_savart.cpp)
# JSON of the `surfaces` parameter (header-only); OpenMP over targets in the
# Biot-Savart kernels; no errno from sqrt, so the segment loop vectorises.
target_link_libraries(uvlm PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_options(uvlm PRIVATE -fno-math-errno)
