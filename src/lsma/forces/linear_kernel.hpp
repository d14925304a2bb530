// The step kernel: internal forces of the spring network (docs/model.md §4, Eq. 20),
//   f_i += S (d_j - d_i),   f_j -= S^T (d_j - d_i),   d = (u, v, phi),
// for every intact spring; for opt the node-frame form of forces/reference_forces.hpp
// (linear_spring_forces). Parallel (OpenMP) with no races and no atomics; each thread writes only
// its own nodes' forces, and every node's sum is taken in one fixed order, so results are
// bit-identical for any thread count. No allocation per call (after the first), no virtual call.
// Two loops give the same bits (docs/performance.md):
//  - node loop: each node sums its springs in the CSR order of NodeSpringAdjacency, reading
//    each block from both ends;
//  - spring sweep (AVX2, springs sorted by i, the default where possible): each spring once,
//    its j-side term parked in a small ring of per-node sums until node j's turn.
#pragma once

#include <vector>

#include "lsma/forces/reference_forces.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// Which instructions the kernel may use. `best`: AVX2 with FMA where the CPU has them
/// (checked once at run time; LSMA_KERNEL=sse2 in the environment declines them), else
/// SSE2. The two paths agree to round-off, not bit for bit; each is bit-identical for any
/// thread count.
/// `avx2_node_loop`: AVX2 + FMA in the node-by-node loop even where the spring sweep could
/// run (the sweep gives the same bits; tests compare the two).
enum class KernelInstructions { best, avx2_node_loop, sse2 };

class SpringForceKernel {
 public:
  explicit SpringForceKernel(KernelInstructions instructions = KernelInstructions::best)
      : instructions_(instructions) {}
  /// True if `best` runs the AVX2 + FMA path here (the CPU has it, LSMA_KERNEL is not sse2).
  static bool avx2_available();

  /// Overwrites fu, fv, fphi (length n) with the internal forces at displacement (u, v, phi).
  void compute(const Lattice& lat, const double* u, const double* v, const double* phi, double* fu,
               double* fv, double* fphi);
  /// The same forces at the listed nodes only (the others untouched), with the bits compute()
  /// gives them: the node loop of the same instructions, whose bits the sweep reproduces.
  /// Serial (a distributed run's boundary points, parallel/distributed_run.hpp).
  void compute_at(const Lattice& lat, const std::vector<int>& nodes, const double* u,
                  const double* v, const double* phi, double* fu, double* fv, double* fphi) const;

  /// The spring sweep needs a ring of 4 doubles per node of the largest spring span, per
  /// thread; beyond this span (a mesh far from banded) the node loop runs instead.
  static constexpr int max_sweep_span = 1 << 16;

 private:
  KernelInstructions instructions_;
  std::vector<double> rings_;  // the sweep's per-thread rings, zero between calls
  int ring_size_ = 0;
};

}  // namespace lsma
