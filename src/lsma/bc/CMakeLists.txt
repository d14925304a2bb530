target_sources(lsma_lib PRIVATE boundary_conditions.cpp)
