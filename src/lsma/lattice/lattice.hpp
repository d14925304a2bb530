// The lattice: lattice points (mesh nodes) and springs (mesh edges), stored as
// structure-of-arrays so that the step kernels stream through flat arrays. No heap object
// per node or spring; all per-spring data lives in a few contiguous vectors.
//
// DOF order per node is (u, v, phi) throughout lsma; phi is counter-clockwise positive.
#pragma once

#include <cstdint>
#include <vector>

#include "lsma/lattice/element_blocks.hpp"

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
  // The fraction of its stiffness a spring has left when its triangles soften (the mean
  // 1 - omega of its triangles, fracture/softening.hpp); it weighs the spring's chord in its
  // ends' chord frames (forces/node_frame_forces.hpp), so that a crack band's dead springs do
  // not turn the frames of the live ones. Empty: every spring counts fully. Length m or 0.
  std::vector<double> frame_weight;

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
  // order (forces/linear_kernel.cpp). Empty otherwise.
  std::vector<int> first_as_i;  // length n + 1, or 0
  int max_span = 0;             // max over springs of j - i: how far ahead a spring reaches
};

struct Lattice {
  NodeArrays nodes;
  SpringArrays springs;
  NodeSpringAdjacency adjacency;

  // What the solvers need to know of the element the springs were mapped from, as plain
  // data set once by mapping/ (map_fe_to_springs); nothing past the mapping sees the element.
  //  - dofs_per_node: 3 when phi carries stiffness (u, v, phi), 2 when it does not (cst,
  //    born): then phi is no unknown of a static solve and has no inertia.
  //  - node_frame_forces: the uniform-phi mode carries energy (opt), the block rows do not sum
  //    to zero (paper Eq. 19 fails), and the linear forces take the node-frame form
  //    (forces/reference_forces.hpp, docs/opt.md).
  //  - edge_moment_factor: the corner moments of a consistent edge load, as a multiple of
  //    Allman's (1 for Allman's quadratic edge displacement, alpha_b = 3/2 for opt's lumped
  //    drilling moments, 0 without phi): bc/edge_load.hpp.
  //  - springs_from_triangles: every block is a sum of its triangles' blocks (false for the
  //    Born model, whose springs are not), so that fracture can release triangles.
  //  - elements: the triangles' own blocks, prepared by mapping/ (add_element_blocks) only
  //    where they are needed (fracture, element co-rotated forces); empty otherwise.
  int dofs_per_node = 3;
  bool node_frame_forces = false;
  double edge_moment_factor = 1.0;
  bool springs_from_triangles = true;
  ElementBlocks elements;

  int n_nodes() const { return nodes.size(); }
  int n_springs() const { return springs.size(); }
  /// Whether phi is a degree of freedom with stiffness.
  bool has_rotation() const { return dofs_per_node == 3; }
  /// Builds `adjacency` from springs.i / springs.j.
  void build_adjacency();
};

/// A spring's stiffness seen in its own frame (n along i->j, s = z x n, docs/model.md §4):
/// the diagonal of R S R^T, R = rows (n, s, z). Units: k_n, k_s [N/m], k_r [N m/rad].
struct SpringFrameStiffness {
  double k_n, k_s, k_r;
};
SpringFrameStiffness spring_frame_stiffness(const Lattice& lat, int s);

/// The scale of a spring force: max over springs of |S|_F L0, the force a unit strain of
/// the stiffest spring gives [N]. Normalises spurious forces (rotation study and tests).
double spring_force_scale(const Lattice& lat);

}  // namespace lsma
