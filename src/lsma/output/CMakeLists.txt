target_sources(lsma_lib PRIVATE vtu_writer.cpp)
