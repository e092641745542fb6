alula_add_plugin(nodal_force SOURCES nodal_force.cpp)
