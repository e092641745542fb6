target_sources(alula_kernel PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh_rectangle.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh_annular_sector.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh_cylindrical_sector.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh_spherical_sector.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh_gmsh.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh/mesh_line.cpp)
