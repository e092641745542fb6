alula_add_plugin(rbf_global SOURCES rbf_global.cpp)
