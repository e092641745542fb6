# alula_config: reading, overriding and validating configs. Standalone on purpose (a
# fuzzer drives it): nlohmann_json, muparser, the SDK headers and the standard library.
add_library(alula_config STATIC
  error.cpp
  format.cpp
  names.cpp
  source.cpp
  overrides.cpp
  expressions.cpp
  drives.cpp
  user_expressions.cpp
  params.cpp
  schema.cpp)
add_library(Alula::config ALIAS alula_config)
target_include_directories(alula_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(alula_config
  PUBLIC nlohmann_json::nlohmann_json Alula::sdk
  PRIVATE muparser::muparser)
target_compile_features(alula_config PUBLIC cxx_std_20)
target_compile_options(alula_config PRIVATE ${ALULA_WARNINGS})
