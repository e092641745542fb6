alula_add_plugin(aero_coupling SOURCES aero_coupling.cpp)
