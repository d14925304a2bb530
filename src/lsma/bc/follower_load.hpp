// Follower loads: a distributed load that stays normal to a deforming boundary. Each
// boundary edge a->b (counter-clockwise, so that (e_y, -e_x)/|e| is its outward normal, e the
// current edge vector x_b - x_a) carries q L0 along its current outward normal, q [N/m] per
// unit reference length (q > 0 pulls outward). Half goes to each end; for a model with phi
// the ends also get Allman's consistent moments M_b = -M_a = q L0 |e| / 12 (docs/model.md §3.2; the
// moment of a normal line load on the quadratic normal displacement).
#pragma once

#include <array>
#include <cmath>
#include <complex>
#include <vector>

#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct FollowerLoad {
  std::vector<std::array<int, 2>> edges;  // boundary edges a->b, counter-clockwise
  std::vector<double> length0;            // reference lengths [m]
  double q = 0.0;                         // [N/m] per unit reference length (thickness included)
  bool moments = true;                    // add the consistent end moments (models with phi)
};

/// The boundary edges whose both ends are in `nodes`; empty if none.
FollowerLoad follower_load_on(const TriMesh& mesh, const std::vector<int>& nodes, double q,
                              bool moments);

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
    const T f = 0.5 * q * load.length0[k] / len;  // half of q L0, times the unit outward normal
    fx[a] += f * ey;
    fy[a] -= f * ex;
    fx[b] += f * ey;
    fy[b] -= f * ex;
    if (load.moments) {
      const T m = q * load.length0[k] * len / 12.0;
      moment[b] += m;
      moment[a] -= m;
    }
  }
}

}  // namespace lsma
