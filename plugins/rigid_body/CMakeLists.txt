alula_add_plugin(rigid_body SOURCES rigid_body.cpp)
