alula_add_plugin(total_joint SOURCES total_joint.cpp)
