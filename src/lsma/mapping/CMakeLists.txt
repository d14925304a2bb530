target_sources(lsma_lib PRIVATE spring_mapping.cpp audit.cpp born_model.cpp)
