// The node-frame forces (forces/node_frame_forces.hpp) as two sweeps over the springs, for
// AVX2 + FMA CPUs and lattices whose springs are sorted by their node i (every lattice of
// map_fe_to_springs). Used by NodeFrameForceKernel; not a public interface.
//
// The node loop of node_frame_forces.cpp visits every spring from both ends and, per node,
// first goes over its chords for the frame and then over its springs again for the forces:
// each spring's 3x3 block is read twice per step and every slot branches on the node's side.
// Here each spring is read once per pass:
//  1. frames: the chord sums of node a's frame, y = F21 - F12 and x = w + F11 + F22, add one
//     term per chord, and that term is the same seen from either end (both the chord X_ab and
//     the relative displacement u_b - u_a change sign). So each spring's term goes to its
//     node i's registers and to node j's entry of a ring, as the linear sweep parks its j-side
//     terms (forces/linear_kernel.cpp). The frame is kept as (cos - 1, sin, cos, offset).
//  2. forces: f_i = Rhat_i S D_i and f_j = -Rhat_j S^T D_j, where D_i and D_j are the spring's
//     relative displacement turned into its two ends' frames. The rotation Rhat_a is the same
//     for every spring of node a, so it is applied once per node to the sum of its unrotated
//     terms: per spring only D_i, D_j and two 3x3 products are left, as in the linear sweep.
// The two passes run in one sweep, the frames `span` nodes ahead of the forces (a spring's
// forces need both ends' frames), so both read the same window of the lattice while it is in
// cache. Each node's sums have one fixed order (its springs as node j in increasing id, then as
// node i in increasing id), whatever the thread count, so the results are the same bits for 1, 2 or
// more threads; node_frame_force_at() evaluates one node alone in that order, with the same
// bits. They agree with the node loop to round-off, not bit for bit.
#pragma once

#include <cstddef>
#include <vector>

#include "lsma/lattice/lattice.hpp"

namespace lsma {
enum class NodeFrame;  // forces/node_frame_forces.hpp
}

namespace lsma::detail {

/// What the node-frame force loops read (the sweep and the node loop alike), gathered once
/// per call.
struct NodeFrameArrays {
  const double* __restrict u;
  const double* __restrict v;
  const double* __restrict phi;
  const double* __restrict x0;
  const double* __restrict y0;
  const int* __restrict si;
  const int* __restrict sj;
  const double* __restrict block;
  const SpringState* __restrict state;
  const int* __restrict offset;  // CSR (NodeSpringAdjacency), for the node-by-node loops
  const int* __restrict slot;
  const int* __restrict first;      // first_as_i, for the sweep (null when empty)
  const double* __restrict weight;  // the springs' frame weights, or null (all 1)
  bool chords;                      // NodeFrame::chords
  bool offsets;                     // opt with chord frames: the offset phi - angle per node
};
NodeFrameArrays node_frame_arrays(const Lattice& lat, NodeFrame frame, const double* u,
                                  const double* v, const double* phi);

/// True if the sweep can run on `lat`: AVX2 + FMA here (SpringForceKernel::avx2_available),
/// springs sorted by i with i < j, and a span below SpringForceKernel::max_sweep_span.
bool node_frame_sweep_applies(const Lattice& lat);

/// What the sweep keeps between calls (sized on first use; no allocation per call after it).
struct NodeFrameSweepScratch {
  // per thread three rings of 4 doubles per node: the chord sums, the frames (cos - 1, sin,
  // cos, opt's offset phi - angle) and the force sums; the sums are zero between calls
  std::vector<double> rings;
  int ring_size = 0;
};

/// Overwrites fu, fv, fphi (length n) with the node-frame forces. Requires
/// node_frame_sweep_applies(lat).
void node_frame_sweep(const Lattice& lat, NodeFrame frame, const double* u, const double* v,
                      const double* phi, double* fu, double* fv, double* fphi,
                      NodeFrameSweepScratch& scratch);

/// The same forces at the listed nodes only, node by node, with the sweep's bits. Serial.
/// Requires node_frame_sweep_applies(lat).
void node_frame_force_at(const Lattice& lat, NodeFrame frame, const int* nodes, std::size_t count,
                         const double* u, const double* v, const double* phi, double* fu,
                         double* fv, double* fphi);

}  // namespace lsma::detail
