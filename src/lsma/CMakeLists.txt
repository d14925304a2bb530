# The core library: each concern lists its own sources. verify/ (the studies) is a target of
# its own (top-level CMakeLists.txt).
foreach(dir core fem mesh lattice forces mapping bc statics dynamics fracture io output run)
  add_subdirectory(${dir})
endforeach()
# Distributed runs (docs/parallel.md): only with LSMA_MPI (top-level CMakeLists.txt).
if(LSMA_MPI)
  add_subdirectory(parallel)
endif()
