cmake_minimum_required(VERSION 3.25)
project(lsma VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LSMA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LSMA_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(LSMA_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# CHOLMOD (SuiteSparse): the sequentially linear analysis updates its factor after each event.
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(CHOLMOD REQUIRED)
# zlib (Debian zlib1g-dev): the VTU files' binary arrays are zlib-compressed (output/vtk_xml.hpp).
find_package(ZLIB REQUIRED)
# Distributed runs (docs/parallel.md): MPI (Debian libopenmpi-dev) and the METIS partitioner
# (libmetis-dev, cmake/FindMETIS.cmake). On by default where both are found; OFF builds the
# one-process program exactly as without them.
find_package(MPI COMPONENTS CXX QUIET)
find_package(METIS QUIET)
if(MPI_CXX_FOUND AND METIS_FOUND)
  set(lsma_mpi_default ON)
else()
  set(lsma_mpi_default OFF)
endif()
option(LSMA_MPI "Build the distributed parts (needs MPI and METIS)" ${lsma_mpi_default})
if(LSMA_MPI)
  find_package(MPI COMPONENTS CXX REQUIRED)
  find_package(METIS REQUIRED)
  message(STATUS "LSMA_MPI: MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE}), METIS ${METIS_LIBRARY}")
else()
  message(STATUS "LSMA_MPI off: one-process build (MPI found: ${MPI_CXX_FOUND}, METIS found: "
                 "${METIS_FOUND})")
endif()
# Distributed static solves (docs/parallel.md, "Static solves (PETSc)"): PETSc (Debian
# petsc-dev, built on Open MPI, with hypre and MUMPS) through pkg-config. On by default with
# LSMA_MPI where PETSc is found; without it a static deck under mpirun is refused, as before.
if(LSMA_MPI)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(PETSC QUIET IMPORTED_TARGET PETSc)
  endif()
endif()
if(LSMA_MPI AND PETSC_FOUND)
  set(lsma_petsc_default ON)
else()
  set(lsma_petsc_default OFF)
endif()
option(LSMA_PETSC "Solve static decks under mpirun with PETSc (needs LSMA_MPI)" ${lsma_petsc_default})
if(LSMA_PETSC)
  if(NOT LSMA_MPI)
    message(FATAL_ERROR "LSMA_PETSC needs LSMA_MPI")
  endif()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
  message(STATUS "LSMA_PETSC: PETSc ${PETSC_VERSION} (${PETSC_LIBRARY_DIRS})")
elseif(LSMA_MPI)
  message(STATUS "LSMA_PETSC off: static decks do not run under mpirun (PETSc found: "
                 "${PETSC_FOUND})")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# No floating-point contraction: g++ fuses a * b + c into one FMA wherever the target has FMA
# (-ffp-contract=fast is its default for C++), which makes the bits depend on the flags and on
# which functions carry target("avx2,fma"). With it off, every FMA in lsma is one the source
# asks for (the AVX2 kernel's _mm256_fmadd_pd); on the build of 2026-12-17 it changed no bit of
# `lsma verify ct` or `verify waves` (docs/performance.md, "Determinism").
add_compile_options(-ffp-contract=off)
if(LSMA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The library: one folder per concern, each listing its own sources.
add_library(lsma_lib STATIC)
set_target_properties(lsma_lib PROPERTIES OUTPUT_NAME lsma)
target_include_directories(lsma_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(lsma_lib PUBLIC LSMA_VERSION="${PROJECT_VERSION}")
target_link_libraries(lsma_lib PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus
  nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX CHOLMOD::CHOLMOD ZLIB::ZLIB)
add_subdirectory(src/lsma)

# The paper's verification studies: their own library on top of the core one. They find
# their data (meshes, figure scripts) at run time (verify/data_dir.hpp): CMake copies
# examples/ and scripts/ to build/share/lsma, beside the binary, and `cmake --install` puts
# them in <prefix>/share/lsma.
add_library(lsma_studies STATIC)
target_link_libraries(lsma_studies PUBLIC lsma_lib)
add_subdirectory(src/lsma/verify)
add_custom_target(lsma_data ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/examples
          ${CMAKE_BINARY_DIR}/share/lsma/examples
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/scripts
          ${CMAKE_BINARY_DIR}/share/lsma/scripts
  COMMENT "Copying examples/ and scripts/ to share/lsma (the studies' run-time data)")

# The command-line program, built to build/lsma.
add_executable(lsma apps/lsma_main.cpp)
target_link_libraries(lsma PRIVATE lsma_studies CLI11::CLI11)
if(LSMA_MPI)  # mpirun -np N lsma run DECK: the distributed run (parallel/distributed_run.hpp)
  target_compile_definitions(lsma PRIVATE LSMA_MPI=1)
endif()
if(LSMA_PETSC)  # ... and of a static deck (parallel/petsc_static_solve.hpp)
  target_compile_definitions(lsma PRIVATE LSMA_PETSC=1)
endif()
set_target_properties(lsma PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(lsma lsma_data)
include(GNUInstallDirs)
install(TARGETS lsma RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY examples scripts DESTINATION ${CMAKE_INSTALL_DATADIR}/lsma)

# The Python module (python/, docs/python.md): on by default where pybind11 is found (Debian
# pybind11-dev), for /usr/bin/python3. Off under the sanitizers: an extension built with ASan
# only loads into a python that has its runtime preloaded.
if(NOT LSMA_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
endif()
option(LSMA_PYTHON "Build the Python module lsma (needs pybind11)" ${pybind11_FOUND})
if(LSMA_PYTHON AND LSMA_SANITIZE)
  message(STATUS "LSMA_SANITIZE: the Python module is not built")
  set(LSMA_PYTHON OFF)
endif()
if(LSMA_PYTHON)
  if(NOT pybind11_FOUND)
    find_package(pybind11 CONFIG REQUIRED)
  endif()
  add_subdirectory(python)
endif()

if(LSMA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LSMA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
