# The k-d tree of the neighbourhood search: Debian's libnanoflann-dev (header only).
find_package(nanoflann REQUIRED)
alula_add_plugin(mls_rbf SOURCES mls_rbf.cpp)
target_link_libraries(mls_rbf PRIVATE nanoflann::nanoflann)
