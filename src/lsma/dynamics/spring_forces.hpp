// The step kernel: internal forces of the spring network (spec §4, Eq. 20),
//   f_i += S (d_j - d_i),   f_j -= S^T (d_j - d_i),   d = (u, v, phi),
// for every intact spring. Two passes over flat arrays, both parallel (OpenMP) with no
// races and no atomics:
//   1. springs: each spring writes its two end forces into its own 6 slots of a buffer;
//   2. nodes: each node sums its slots in the CSR order of NodeSpringAdjacency.
// Every node's sum is taken in one fixed order, so results are bit-identical for any
// thread count. No allocation after the first call, no virtual call.
#pragma once

#include <vector>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

class SpringForceKernel {
 public:
  /// Overwrites fu, fv, fphi (length n) with the internal forces at displacement (u, v, phi).
  void compute(const Lattice& lat, const double* u, const double* v, const double* phi, double* fu,
               double* fv, double* fphi);

 private:
  std::vector<double> slots_;  // 3 values per slot: slot 2s + side of spring s, length 6m
};

}  // namespace lsma
