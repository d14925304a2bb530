// The reference forces of the spring network in its small-displacement (linear) form: the
// serial, spring-by-spring definition that the step kernel (forces/linear_kernel.hpp), the
// static assembly (forces/stiffness_entries.hpp) and the tests are measured against.
#pragma once

#include <cstddef>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// The terms the node-frame form adds to the phi columns of the diagonal blocks of the
/// lattice stiffness, for spring s: K_ii(:, phi) += at_i, K_jj(:, phi) += at_j (see below).
struct NodeFramePhiColumns {
  double at_i[3], at_j[3];
};
NodeFramePhiColumns node_frame_phi_columns(const Lattice& lat, int s);

/// Small-displacement internal forces of the spring network, overwriting the outputs (node
/// arrays of length n); equal to -K d of the FE model for an intact lattice (docs/model.md §4).
/// Global-difference form (lsma, cst, born; paper Eq. 20):
///   f_i += S (d_j - d_i),   f_j -= S^T (d_j - d_i).
/// Node-frame form (opt): the linear limit of docs/model.md §8's measure, each end turned by its
/// own phi, with r = (Y_j - Y_i, -(X_j - X_i), 0) from the reference positions:
///   f_i += S (d_j - d_i + phi_i r),   f_j -= S^T (d_j - d_i + phi_j r).
/// Why: K annihilates a rigid rotation about node a (u_b = -theta Y_ab, v_b = theta X_ab,
/// phi = theta), so K_aa e_phi = sum_b S_ab (e_phi - r_ab): the diagonal block is not the sum
/// of the springs' blocks once the uniform-phi mode carries energy, and the phi_a r terms are
/// exactly what is missing. For lsma and cst the same terms sum to zero at an intact node,
/// so those models keep the simpler form (and their results after breakage).
/// The serial reference; the step kernel is forces/linear_kernel.
void linear_spring_forces(const Lattice& lat, const double* u, const double* v, const double* phi,
                          double* fu, double* fv, double* fphi);

/// The same, generic in the scalar (the Newton solver differentiates it by the complex step).
template <class T>
void linear_forces_generic(const Lattice& lat, const T* u, const T* v, const T* phi, T* fu, T* fv,
                           T* fphi) {
  const int n = lat.n_nodes();
  const bool framed = lat.node_frame_forces;
  for (int a = 0; a < n; ++a) fu[a] = fv[a] = fphi[a] = T(0.0);
  for (int s = 0; s < lat.n_springs(); ++s) {
    if (lat.springs.state[s] != SpringState::intact) continue;
    const int i = lat.springs.i[s], j = lat.springs.j[s];
    const double* S = &lat.springs.block[9 * static_cast<std::size_t>(s)];
    const T d0 = u[j] - u[i], d1 = v[j] - v[i], d2 = phi[j] - phi[i];
    T a0 = d0, a1 = d1, b0 = d0, b1 = d1;  // (u, v) of the relative displacement seen at i, at j
    if (framed) {
      const double X = lat.nodes.x0[j] - lat.nodes.x0[i], Y = lat.nodes.y0[j] - lat.nodes.y0[i];
      a0 += phi[i] * Y;
      a1 -= phi[i] * X;
      b0 += phi[j] * Y;
      b1 -= phi[j] * X;
    }
    fu[i] += S[0] * a0 + S[1] * a1 + S[2] * d2;
    fv[i] += S[3] * a0 + S[4] * a1 + S[5] * d2;
    fphi[i] += S[6] * a0 + S[7] * a1 + S[8] * d2;
    fu[j] -= S[0] * b0 + S[3] * b1 + S[6] * d2;
    fv[j] -= S[1] * b0 + S[4] * b1 + S[7] * d2;
    fphi[j] -= S[2] * b0 + S[5] * b1 + S[8] * d2;
  }
}

}  // namespace lsma
