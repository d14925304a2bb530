target_sources(lsma_lib PRIVATE problem.cpp static_run.cpp)
