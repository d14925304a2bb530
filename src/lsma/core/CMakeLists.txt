target_sources(lsma_lib PRIVATE error.cpp exact_sum.cpp state_archive.cpp)
