# The partition, the halo exchange, the local lattice and the distributed run (docs/parallel.md).
# Compiled with MPI's and METIS's flags as an object library whose objects go into lsma_lib: no
# other source's compile line changes, and lsma_lib links MPI and METIS for them.
add_library(lsma_parallel OBJECT partition.cpp halo_exchange.cpp mpi_session.cpp local_lattice.cpp
  distributed_run.cpp distributed_checkpoint.cpp partition_report.cpp)
target_include_directories(lsma_parallel PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(lsma_parallel PUBLIC MPI::MPI_CXX METIS::METIS)
# The library headers the distributed run includes (header-only targets: their include paths).
target_link_libraries(lsma_parallel PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
# lsma_lib is position independent where the Python module links it (python/CMakeLists.txt).
set_target_properties(lsma_parallel PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_sources(lsma_lib PRIVATE $<TARGET_OBJECTS:lsma_parallel>)
target_link_libraries(lsma_lib PUBLIC $<LINK_ONLY:MPI::MPI_CXX> $<LINK_ONLY:METIS::METIS>)
# The static solve with PETSc (LSMA_PETSC): its own object library, so that PETSc's include path
# reaches only its source.
if(LSMA_PETSC)
  add_library(lsma_petsc OBJECT petsc_static_solve.cpp)
  target_include_directories(lsma_petsc PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(lsma_petsc PUBLIC MPI::MPI_CXX PkgConfig::PETSC METIS::METIS)
  target_link_libraries(lsma_petsc PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus
    nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX CHOLMOD::CHOLMOD)
  set_target_properties(lsma_petsc PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(lsma_lib PRIVATE $<TARGET_OBJECTS:lsma_petsc>)
  target_link_libraries(lsma_lib PUBLIC $<LINK_ONLY:PkgConfig::PETSC>)
endif()
