target_sources(lsma_lib PRIVATE lattice.cpp spring_measures.cpp)
