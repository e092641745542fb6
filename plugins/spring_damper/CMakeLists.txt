alula_add_plugin(spring_damper SOURCES spring_damper.cpp)
