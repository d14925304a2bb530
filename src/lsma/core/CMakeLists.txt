target_sources(lsma_lib PRIVATE error.cpp state_archive.cpp)
