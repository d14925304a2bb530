# Google Benchmark programs (configure with -DLSMA_BUILD_BENCH=ON).
find_package(benchmark REQUIRED)

add_executable(lsma_bench_step bench_step.cpp)
target_link_libraries(lsma_bench_step PRIVATE lsma_lib benchmark::benchmark)
set_target_properties(lsma_bench_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(lsma_bench_fracture bench_fracture.cpp)
target_link_libraries(lsma_bench_fracture PRIVATE lsma_lib benchmark::benchmark)
set_target_properties(lsma_bench_fracture PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(lsma_bench_softening bench_softening.cpp)
target_link_libraries(lsma_bench_softening PRIVATE lsma_lib benchmark::benchmark)
set_target_properties(lsma_bench_softening PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(lsma_bench_sequentially_linear bench_sequentially_linear.cpp)
target_link_libraries(lsma_bench_sequentially_linear PRIVATE lsma_lib benchmark::benchmark)
set_target_properties(lsma_bench_sequentially_linear PROPERTIES RUNTIME_OUTPUT_DIRECTORY
  ${CMAKE_BINARY_DIR}/bench)
add_executable(lsma_bench_sums bench_sums.cpp)
target_link_libraries(lsma_bench_sums PRIVATE lsma_lib benchmark::benchmark)
set_target_properties(lsma_bench_sums PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
add_executable(lsma_bench_threads bench_threads.cpp)
target_link_libraries(lsma_bench_threads PRIVATE lsma_lib benchmark::benchmark)
set_target_properties(lsma_bench_threads PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
# MPI latency and bandwidth (docs/performance.md), with LSMA_MPI: a plain MPI program.
if(LSMA_MPI)
  add_executable(lsma_bench_mpi_pingpong bench_mpi_pingpong.cpp)
  target_link_libraries(lsma_bench_mpi_pingpong PRIVATE MPI::MPI_CXX)
  set_target_properties(lsma_bench_mpi_pingpong PROPERTIES RUNTIME_OUTPUT_DIRECTORY
    ${CMAKE_BINARY_DIR}/bench)
endif()
