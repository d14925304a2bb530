// The lattice stiffness K entry by entry, read off the springs: the one definition behind the
// static assembly (statics/static_solver.cpp), the stable time step (dynamics/
// stable_time_step.cpp), the mapping audit (mapping/audit.cpp) and the Bloch analysis of the
// wave study (verify/waves_study.cpp, with a phase per entry), so that each sees the
// same K as the forces of forces/reference_forces.hpp (f = -K d, tested).
//
// For every intact spring s = (i, j) with block S (row-major, 3x3), in spring order:
//   K_ii += S,   K_jj += S^T,   K_ij = -S,   K_ji = -S^T,
// and then, for a lattice whose linear forces take the node-frame form (opt), the terms of
// each spring in the phi columns of the diagonal blocks, K_ii(:, phi) += at_i,
// K_jj(:, phi) += at_j (node_frame_phi_columns). Only the first nd DOFs of (u, v, phi) are
// visited (nd = 2: phi is no DOF). The order is fixed, so every sum built from the entries
// has the same bits on every run.
#pragma once

#include <Eigen/Sparse>
#include <cstddef>
#include <vector>

#include "lsma/forces/reference_forces.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// Calls emit(a, p, b, q, value): K(nd a + p, nd b + q) += value, for every entry above;
/// a == b for the diagonal blocks. nd is 2 or 3.
template <class Emit>
void for_each_stiffness_entry(const Lattice& lat, int nd, Emit&& emit) {
  const auto& sp = lat.springs;
  for (int s = 0; s < sp.size(); ++s) {
    if (sp.state[s] != SpringState::intact) continue;
    const double* S = &sp.block[9 * static_cast<std::size_t>(s)];
    const int i = sp.i[s], j = sp.j[s];
    for (int p = 0; p < nd; ++p)
      for (int q = 0; q < nd; ++q) {
        const double spq = S[3 * p + q];
        emit(i, p, i, q, spq);   // K_ii += S
        emit(j, q, j, p, spq);   // K_jj += S^T
        emit(i, p, j, q, -spq);  // K_ij = -S
        emit(j, q, i, p, -spq);  // K_ji = -S^T
      }
  }
  if (!lat.node_frame_forces || nd < 3) return;
  for (int s = 0; s < sp.size(); ++s) {
    if (sp.state[s] != SpringState::intact) continue;
    const NodeFramePhiColumns c = node_frame_phi_columns(lat, s);
    for (int p = 0; p < 3; ++p) {
      emit(sp.i[s], p, sp.i[s], 2, c.at_i[p]);
      emit(sp.j[s], p, sp.j[s], 2, c.at_j[p]);
    }
  }
}

/// The lattice stiffness in the active DOFs (lat.dofs_per_node per node, node-major), from
/// for_each_stiffness_entry: the K of the static solve, the audit and the tests.
Eigen::SparseMatrix<double> assemble_lattice_stiffness(const Lattice& lat);

}  // namespace lsma
