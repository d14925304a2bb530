// Element co-rotation of the spring forces (docs/model.md §8, the other route). A spring's block
// is the sum of its two triangles' blocks, S_ab = -(K^e1_ab + K^e2_ab); here each triangle
// keeps its own blocks and measures its springs' relative displacements in its own frame,
// turned by the rotation omega_e of the polar decomposition of its deformation gradient:
//   D_ab = R(omega_e)^T (x_b - x_a) - (X_b - X_a),  dphi_ab = phi_b - phi_a,
//   f_a += R(omega_e) sum_{b in e, b != a} S^e_ab [D_ab ; dphi_ab],  S^e_ab = -K^e_ab.
// Each triangle's forces are K_e times its co-rotated displacements turned by one rotation,
// so they balance (force and moment) element by element; a rigid motion gives D = 0; and the
// linear limit is K d (each K_e annihilates a rigid rotation about any of its corners).
// For opt, whose K_e does not annihilate a uniform phi, corner a also adds
// (phi_a - omega_e) (Y_ab, -X_ab) to D_ab: K_e times the co-rotated displacements with the
// corner rotations measured from omega_e (phi_a - omega_e), as in the node-frame form of
// forces/reference_forces.hpp. The price: 54 values per triangle (about twice the spring blocks),
// and a frame that a crack through the triangle smears.
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <vector>

#include "lsma/core/exact_sum.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// The largest co-rotated relative displacement |D| / L0 over the triangles' intact edges:
/// the strain the construction sees (zero under any rigid motion).
double max_corotated_edge_strain(const ElementBlocks& eb, const NodeArrays& nodes, const double* u,
                                 const double* v);

/// Copies the springs' states into the triangles' edge flags (after a break pass).
void sync_broken_edges(ElementBlocks& eb, const Lattice& lat);

/// Triangle e's co-rotation: the rotation of the polar decomposition of its deformation
/// gradient F, atan2(F21 - F12, F11 + F22), as its cosine c and sine s, cos - 1 formed without
/// cancelling, and the angle omega itself only where the blocks need it (opt's offsets,
/// eb.phi_offsets; 0 otherwise: the other models' K_e annihilate a uniform phi, so nothing
/// reads it).
template <class T>
struct CorotatedFrame {
  T omega, c, s, c_minus_1;
};
/// The arguments (y, x) of triangle e's rotation angle, (F21 - F12, F11 + F22) times det A > 0,
/// from its reference edges A = [X1 - X0, X2 - X0] = [A11 A12; A21 A22] and its displacement
/// differences (du_k, dv_k) = (u_k - u_0, v_k - v_0).
template <class T>
inline void corotation_arguments(double A11, double A12, double A21, double A22, const T& du1,
                                 const T& du2, const T& dv1, const T& dv2, T& y, T& x) {
  // F = I + H, H the displacement gradient [du1 du2; dv1 dv2] A^-1, A^-1 = adj(A) / det.
  // Times det > 0 (counter-clockwise corners), which turns nothing and leaves no division:
  // y = det (H21 - H12), x = 2 det + det (H11 + H22). Both are formed from the displacements
  // alone: adding the reference edges and taking them off again would leave a round-off floor
  // of the reference geometry's size in the forces (no small load could converge in Newton).
  const double det = A11 * A22 - A12 * A21;
  y = (dv1 * A22 - dv2 * A21) + (du1 * A12 - du2 * A11);
  x = 2.0 * det + ((du1 * A22 - du2 * A21) + (dv2 * A11 - dv1 * A12));
}

/// The rotation by atan2(y, x) straight from the arguments of its angle: cos = x / r,
/// sin = y / r, and for x > 0 cos - 1 = (x - r) / r = -y^2 / (r (r + x)) without cancelling
/// (for x <= 0, x / r - 1 has none); one division: 1 / r = (r + x) / (r (r + x)) where
/// r + x > 0. No atan2, cosine or sine (as the chord frames of forces/node_frame_forces.cpp).
template <class T>
inline void rotation_of_arguments(const T& y, const T& x, T& c, T& s, T& c_minus_1) {
  using std::sqrt;
  const T r = sqrt(x * x + y * y);
  if (std::real(r) > 0) {
    const bool right = std::real(x) > 0;
    const T q = right ? T(1.0) / (r * (r + x)) : T(0.0);
    const T inv = right ? T((r + x) * q) : T(1.0 / r);
    c = x * inv;
    s = y * inv;
    c_minus_1 = right ? T(-(y * y) * q) : T(c - 1.0);
  } else {  // atan2(0, 0) = 0
    c = T(1.0);
    s = c_minus_1 = T(0.0);
  }
}

template <class T>
CorotatedFrame<T> corotated_frame(const ElementBlocks& eb, const NodeArrays& nodes, std::size_t e,
                                  const T* u, const T* v) {
  const auto& t = eb.tri[e];
  const double A11 = nodes.x0[t[1]] - nodes.x0[t[0]], A12 = nodes.x0[t[2]] - nodes.x0[t[0]];
  const double A21 = nodes.y0[t[1]] - nodes.y0[t[0]], A22 = nodes.y0[t[2]] - nodes.y0[t[0]];
  T y, x;
  corotation_arguments(A11, A12, A21, A22, T(u[t[1]] - u[t[0]]), T(u[t[2]] - u[t[0]]),
                       T(v[t[1]] - v[t[0]]), T(v[t[2]] - v[t[0]]), y, x);
  CorotatedFrame<T> f;
  rotation_of_arguments(y, x, f.c, f.s, f.c_minus_1);
  f.omega = eb.phi_offsets ? frame_atan2(y, x) : T(0.0);
  return f;
}

/// The elastic energy of the co-rotated triangles [J]: sum over the triangles e of
/// weight[e] (1 without weights; a damaged triangle's 1 - omega, 0 released) times
/// 1/2 dhat_e^T K_e dhat_e, dhat_e the corner displacements
/// in the triangle's own frame (translation R(omega_e)^T (x_a - x_0) - (X_a - X_0), rotation
/// phi_a - omega_e), read off the blocks as -1/2 sum_a g_a . dhat_a with g the frame forces of
/// element_corotated_forces. Objective (zero under any rigid motion), >= 0 (each K_e is
/// positive semi-definite), and 1/2 d^T K d of the intact triangles in the linear limit:
/// the energy of the element co-rotated forces, and the ledger's elastic energy for the
/// node-frame forces, which derive from no potential (docs/fracture.md §3). Whole triangles:
/// the edges' broken flags are not read. Summed exactly (core/deterministic_sum.hpp): the
/// same value for any thread count or split of the triangles.
double element_corotated_energy(const ElementBlocks& eb, const NodeArrays& nodes, const double* u,
                                const double* v, const double* phi, const double* weight = nullptr);
/// The same as an exact sum, unrounded, over the listed triangles only (null: all): a share of
/// the ledger (dynamics/ledger_sums.hpp). Each term has triangle_corotated_energy's bits.
ExactSum element_corotated_energy_sum(const ElementBlocks& eb, const NodeArrays& nodes,
                                      const double* u, const double* v, const double* phi,
                                      const double* weight, const std::vector<int>* triangles);
/// The same for triangle e alone, unweighted.
double triangle_corotated_energy(const ElementBlocks& eb, const NodeArrays& nodes, std::size_t e,
                                 const double* u, const double* v, const double* phi);
/// 1/2 d_e^T K_e d_e of triangle e with the displacements as they are (no frame): the energy
/// the linear springs store in it.
double triangle_linear_energy(const ElementBlocks& eb, const NodeArrays& nodes, std::size_t e,
                              const double* u, const double* v, const double* phi);

/// Co-rotated element forces, generic in the scalar (complex step). Overwrites the outputs.
template <class T>
void element_corotated_forces(const ElementBlocks& eb, const NodeArrays& nodes, const T* u,
                              const T* v, const T* phi, T* fu, T* fv, T* fphi) {
  const int n = nodes.size();
  for (int a = 0; a < n; ++a) fu[a] = fv[a] = fphi[a] = T(0.0);
  static constexpr int pairs[6][2] = {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}};
  static constexpr int edge_of_pair[6] = {0, 2, 0, 1, 2, 1};  // edges (0,1), (1,2), (2,0)
  for (std::size_t e = 0; e < eb.tri.size(); ++e) {
    const auto& t = eb.tri[e];
    const CorotatedFrame<T> fr = corotated_frame(eb, nodes, e, u, v);
    const T &omega = fr.omega, &c = fr.c, &s = fr.s, &c_minus_1 = fr.c_minus_1;
    T g[3][3] = {};
    for (int k = 0; k < 6; ++k) {
      const int a = pairs[k][0], b = pairs[k][1];
      if (eb.broken[3 * e + edge_of_pair[k]]) continue;  // a broken spring carries nothing
      const int na = t[a], nb = t[b];
      const double X = nodes.x0[nb] - nodes.x0[na], Y = nodes.y0[nb] - nodes.y0[na];
      const T dx = u[nb] - u[na], dy = v[nb] - v[na];
      // R(omega)^T (X + d) - X, with cos - 1 taken apart from the reference edge
      T d0 = c_minus_1 * X + s * Y + c * dx + s * dy, d1 = -s * X + c_minus_1 * Y - s * dx + c * dy;
      const T d2 = phi[nb] - phi[na];
      if (eb.phi_offsets) {
        const T o = frame_offset(phi[na], omega);
        d0 += o * Y;
        d1 -= o * X;
      }
      const double* S = &eb.block[54 * e + 9 * k];
      g[a][0] += S[0] * d0 + S[1] * d1 + S[2] * d2;
      g[a][1] += S[3] * d0 + S[4] * d1 + S[5] * d2;
      g[a][2] += S[6] * d0 + S[7] * d1 + S[8] * d2;
    }
    for (int a = 0; a < 3; ++a) {
      fu[t[a]] += c * g[a][0] - s * g[a][1];
      fv[t[a]] += s * g[a][0] + c * g[a][1];
      fphi[t[a]] += g[a][2];
    }
  }
}

}  // namespace lsma
