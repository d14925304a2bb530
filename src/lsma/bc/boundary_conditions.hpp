// Supports (prescribed DOFs) and external loads on lattice points.
#pragma once

#include <vector>

#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// One prescribed DOF: node, dof (0 = u, 1 = v, 2 = phi), value [m or rad].
struct PrescribedDof {
  int node;
  int dof;
  double value;
};

struct BoundaryConditions {
  std::vector<PrescribedDof> prescribed;
  std::vector<double> fx, fy, moment;  // external nodal loads [N, N, N m], length n

  explicit BoundaryConditions(int n_nodes = 0) : fx(n_nodes), fy(n_nodes), moment(n_nodes) {}
  int n_nodes() const { return static_cast<int>(fx.size()); }
};

/// Prescribes `dof` = value on every node of the set (later prescriptions of the same DOF
/// replace earlier ones).
void add_support(BoundaryConditions& bc, const std::vector<int>& nodes, int dof, double value);

/// A total force (fx, fy) [N] and moment [N m] split equally over the nodes of the set.
void add_total_load(BoundaryConditions& bc, const std::vector<int>& nodes, double fx, double fy,
                    double moment);

/// The same force and moment on every node of the set.
void add_nodal_load(BoundaryConditions& bc, const std::vector<int>& nodes, double fx, double fy,
                    double moment);

/// A uniform traction (tx, ty) [Pa] on the boundary edges whose two ends are in the set,
/// distributed consistently with the element's displacement field along the edge (one rule
/// with the follower loads: bc/edge_load.hpp): for an edge a->b of length L, each end gets
/// t L (tx, ty)/2, and a lattice with phi adds the corner moments
///   M_b = -M_a = factor t L (tx dy - ty dx) / 12,  (dx, dy) = X_b - X_a,
/// factor = lat.edge_moment_factor. Returns the number of edges loaded (0: the set holds no
/// boundary edge).
int add_edge_traction(BoundaryConditions& bc, const TriMesh& mesh, const Lattice& lat,
                      const std::vector<int>& nodes, double tx, double ty, double thickness);

}  // namespace lsma
