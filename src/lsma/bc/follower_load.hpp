// Follower loads: a distributed load that stays normal to a deforming boundary. Each
// boundary edge a->b (counter-clockwise, so that (e_y, -e_x)/|e| is its outward normal, e the
// current edge vector x_b - x_a) carries q L0 along its current outward normal, q [N/m] per
// unit reference length (q > 0 pulls outward). Its nodal load is the consistent edge load of
// bc/edge_load.hpp on the current edge (the same rule as a fixed traction, so that at zero
// displacement the two agree for every model): half to each end, and for a lattice with phi
// the corner moments M_b = -M_a = factor q L0 |e| / 12 (docs/model.md §3.2).
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <vector>

#include "lsma/bc/edge_load.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct FollowerLoad {
  std::vector<std::array<int, 2>> edges;  // boundary edges a->b, counter-clockwise
  std::vector<double> length0;            // reference lengths [m]
  double q = 0.0;                         // [N/m] per unit reference length (thickness included)
  double moment_factor = 1.0;  // Lattice::edge_moment_factor of the lattice loaded (edge_load.hpp)
};

/// The boundary edges whose both ends are in `nodes`; empty if none.
/// The load takes the lattice's consistent corner moments (Lattice::edge_moment_factor).
FollowerLoad follower_load_on(const TriMesh& mesh, const Lattice& lat,
                              const std::vector<int>& nodes, double q);

/// Adds the load (times scale) at displacement (u, v) to fx, fy, moment (node arrays).
/// Generic in the scalar so that Newton's tangent can be taken by the complex step.
template <class T>
void add_follower_forces(const FollowerLoad& load, const NodeArrays& nodes, const T* u, const T* v,
                         double scale, T* fx, T* fy, T* moment) {
  using std::sqrt;
  const double q = scale * load.q;
  for (std::size_t k = 0; k < load.edges.size(); ++k) {
    const int a = load.edges[k][0], b = load.edges[k][1];
    const T ex = nodes.x0[b] + u[b] - nodes.x0[a] - u[a];
    const T ey = nodes.y0[b] + v[b] - nodes.y0[a] - v[a];
    const T len = sqrt(ex * ex + ey * ey);
    const T f = q * load.length0[k] / len;  // q L0 times the unit outward normal (ey, -ex)/|e|
    // F x e = q L0 (ey^2 + ex^2) / |e| = q L0 |e|, formed without the cancellation
    add_consistent_edge_load(a, b, T(f * ey), T(-f * ex), T(q * load.length0[k] * len),
                             load.moment_factor, fx, fy, moment);
  }
}

}  // namespace lsma
