target_sources(lsma_lib PRIVATE spring_mapping.cpp element_blocks.cpp audit.cpp born_model.cpp)
