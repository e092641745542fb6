# The k-d tree: nanoflann, header-only (Debian libnanoflann-dev).
find_package(nanoflann REQUIRED)
alula_add_plugin(nearest SOURCES nearest.cpp)
target_link_libraries(nearest PRIVATE nanoflann::nanoflann)
