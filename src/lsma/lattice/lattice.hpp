// The lattice: lattice points (mesh nodes) and springs (mesh edges), stored as
// structure-of-arrays so that the step kernels stream through flat arrays. No heap object
// per node or spring; all per-spring data lives in a few contiguous vectors.
//
// DOF order per node is (u, v, phi) throughout lsma; phi is counter-clockwise positive.
#pragma once

#include <cstdint>
#include <vector>

#include "lsma/fem/element_model.hpp"

namespace lsma {

/// Bits of NodeArrays::fixed: which DOFs of a node are prescribed.
enum DofBit : std::uint8_t { dof_u = 1, dof_v = 2, dof_phi = 4 };

struct NodeArrays {
  std::vector<double> x0, y0;       // reference position [m], length n
  std::vector<double> u, v;         // displacement [m], length n
  std::vector<double> phi;          // rotation [rad], length n
  std::vector<double> mass;         // lumped translational mass [kg], length n (docs/model.md §5)
  std::vector<double> inertia;      // rotational inertia of phi [kg m^2], length n
  std::vector<std::uint8_t> fixed;  // DofBit mask of prescribed DOFs, length n

  int size() const { return static_cast<int>(x0.size()); }
  void resize(int n);
};

enum class SpringState : std::uint8_t { intact = 0, broken = 1 };

struct SpringArrays {
  std::vector<int> i, j;  // end nodes, i < j, length m
  // The spring's 3x3 block S_ij = -K_ij of the assembled FE stiffness (docs/model.md §4, Eq. 20),
  // global frame, row-major, 9 values per spring (length 9m). Internal forces:
  //   f_i += S (d_j - d_i),   f_j -= S^T (d_j - d_i),   d = (u, v, phi).
  std::vector<double> block;
  std::vector<double> length0;  // reference length [m], length m
  std::vector<int> region;      // lowest mesh region of the triangles on the edge, length m
  std::vector<std::uint8_t> on_interface;  // 1 if the edge separates two regions, length m
  std::vector<SpringState> state;          // length m

  int size() const { return static_cast<int>(i.size()); }
  void resize(int m);
};

/// Springs incident to each node, compressed-row: node a's entries are
/// slot[offset[a] .. offset[a+1]), in increasing spring id (a fixed order, so that gathers
/// are deterministic whatever the thread count). A slot is 2 s + side: spring s = slot / 2,
/// side 0 when a is its node i, 1 when a is its node j.
struct NodeSpringAdjacency {
  std::vector<int> offset;  // length n + 1
  std::vector<int> slot;    // length 2m
  // When the springs are sorted by their node i and every i < j (every lattice of
  // map_fe_to_springs: sorted (i, j)), node a's springs as node i are the contiguous ids
  // first_as_i[a] .. first_as_i[a+1]) and the step kernel can sweep the springs once in id
  // order (dynamics/spring_forces.cpp). Empty otherwise.
  std::vector<int> first_as_i;  // length n + 1, or 0
  int max_span = 0;             // max over springs of j - i: how far ahead a spring reaches
};

struct Lattice {
  ElementModel model = ElementModel::lsma;
  NodeArrays nodes;
  SpringArrays springs;
  NodeSpringAdjacency adjacency;

  int n_nodes() const { return nodes.size(); }
  int n_springs() const { return springs.size(); }
  /// Builds `adjacency` from springs.i / springs.j.
  void build_adjacency();
};

/// A spring's stiffness seen in its own frame (n along i->j, s = z x n, docs/model.md §4):
/// the diagonal of R S R^T, R = rows (n, s, z). Units: k_n, k_s [N/m], k_r [N m/rad].
struct SpringFrameStiffness {
  double k_n, k_s, k_r;
};
SpringFrameStiffness spring_frame_stiffness(const Lattice& lat, int s);

/// Whether the lattice's linear forces take the node-frame form (below): for a model whose
/// uniform-phi mode carries energy (opt), whose block rows do not sum to zero.
inline bool linear_forces_in_node_frames(const Lattice& lat) {
  return uniform_phi_carries_energy(lat.model);
}

/// The terms the node-frame form adds to the phi columns of the diagonal blocks of the
/// lattice stiffness, for spring s: K_ii(:, phi) += at_i, K_jj(:, phi) += at_j (see below).
struct NodeFramePhiColumns {
  double at_i[3], at_j[3];
};
NodeFramePhiColumns node_frame_phi_columns(const Lattice& lat, int s);

/// The scale of a spring force: max over springs of |S|_F L0, the force a unit strain of
/// the stiffest spring gives [N]. Normalises spurious forces (rotation study and tests).
double spring_force_scale(const Lattice& lat);

/// Small-displacement internal forces of the spring network, overwriting the outputs (node
/// arrays of length n); equal to -K d of the FE model for an intact lattice (docs/model.md §4).
/// Global-difference form (lsma, cst, born; paper Eq. 20):
///   f_i += S (d_j - d_i),   f_j -= S^T (d_j - d_i).
/// Node-frame form (opt): the linear limit of docs/model.md §8, each end turned by its own
/// phi, with r = (Y_j - Y_i, -(X_j - X_i), 0) from the reference positions:
///   f_i += S (d_j - d_i + phi_i r),   f_j -= S^T (d_j - d_i + phi_j r).
/// Why: K annihilates a rigid rotation about node a (u_b = -theta Y_ab, v_b = theta X_ab,
/// phi = theta), so K_aa e_phi = sum_b S_ab (e_phi - r_ab): the diagonal block is not the sum
/// of the springs' blocks once the uniform-phi mode carries energy, and the phi_a r terms are
/// exactly what is missing. For lsma and cst the same terms sum to zero at an intact node,
/// so those models keep the simpler form (and their results after breakage).
/// The serial reference; the step kernel is dynamics/spring_forces.
void linear_spring_forces(const Lattice& lat, const double* u, const double* v, const double* phi,
                          double* fu, double* fv, double* fphi);

/// The same, generic in the scalar (the Newton solver differentiates it by the complex step).
template <class T>
void linear_forces_generic(const Lattice& lat, const T* u, const T* v, const T* phi, T* fu, T* fv,
                           T* fphi) {
  const int n = lat.n_nodes();
  const bool framed = linear_forces_in_node_frames(lat);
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
