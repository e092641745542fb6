alula_add_plugin(beam3 SOURCES beam3.cpp)
