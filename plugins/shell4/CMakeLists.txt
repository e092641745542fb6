alula_add_plugin(shell4 SOURCES shell4.cpp shell_geometry.cpp shell_material.cpp
                 shell_inertia.cpp)
