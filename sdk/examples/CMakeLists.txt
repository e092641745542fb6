# The example plugin: the whole contract in one file, built and checked like any other.
alula_add_plugin(example SOURCES example_spring.cpp)
