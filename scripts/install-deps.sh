#!/usr/bin/env bash
# Installs the Debian 12 packages lsma builds and tests with (only those missing).
# python3-numpy and python3-matplotlib draw the dispersion figure of `lsma verify waves`
# (scripts/plot_waves.py); without them the study still runs and says the figure is missing.
# zlib1g-dev compresses the VTU files' binary arrays; python3-vtk9 reads them back in a test
# (tests/output/test_vtu_readback.cpp, skipped without it). pybind11-dev builds the Python
# module (python/, docs/python.md; without it the module is not built). libopenmpi-dev (with
# mpirun) and libmetis-dev build the distributed parts (docs/parallel.md; without them
# LSMA_MPI is off and the build is the one-process one). petsc-dev (PETSc on Open MPI, with
# hypre and MUMPS) solves static decks under mpirun (docs/parallel.md, "Static solves (PETSc)";
# without it LSMA_PETSC is off and mpirun refuses them).
set -euo pipefail
packages=(cmake g++ make clang-format python3 libeigen3-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
          libgtest-dev libbenchmark-dev libsuitesparse-dev zlib1g-dev python3-numpy python3-matplotlib
          python3-vtk9
          pybind11-dev libopenmpi-dev libmetis-dev petsc-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
