alula_add_plugin(clamp SOURCES clamp.cpp)
