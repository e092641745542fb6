alula_add_plugin(drag_load SOURCES drag_load.cpp)
