target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/model.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/sections.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/builder.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/nodes_section.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/instances_section.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/instance_generation.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/readers.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/node_sets.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/evaluate.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/model/schema_document.cpp)
