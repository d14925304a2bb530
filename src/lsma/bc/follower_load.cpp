#include "lsma/bc/follower_load.hpp"

#include <cmath>

#include "lsma/mesh/boundary_edges.hpp"

namespace lsma {

FollowerLoad follower_load_on(const TriMesh& mesh, const std::vector<int>& nodes, double q, bool moments) {
  std::vector<char> in_set(mesh.n_nodes(), 0);
  for (int a : nodes) in_set[a] = 1;
  FollowerLoad load;
  load.q = q;
  load.moments = moments;
  for (const auto& e : boundary_edges(mesh))
    if (in_set[e[0]] && in_set[e[1]]) {
      load.edges.push_back(e);
      load.length0.push_back(std::hypot(mesh.x[e[1]] - mesh.x[e[0]], mesh.y[e[1]] - mesh.y[e[0]]));
    }
  return load;
}

void add_follower_forces(const FollowerLoad& load, const NodeArrays& nodes, const double* u, const double* v,
                         double scale, double* fx, double* fy, double* moment) {
  const double q = scale * load.q;
  for (std::size_t k = 0; k < load.edges.size(); ++k) {
    const int a = load.edges[k][0], b = load.edges[k][1];
    const double ex = nodes.x0[b] + u[b] - nodes.x0[a] - u[a];
    const double ey = nodes.y0[b] + v[b] - nodes.y0[a] - v[a];
    const double len = std::hypot(ex, ey);
    const double f = 0.5 * q * load.length0[k] / len;  // half of q L0, times the unit normal
    fx[a] += f * ey;
    fy[a] -= f * ex;
    fx[b] += f * ey;
    fy[b] -= f * ex;
    if (load.moments) {
      const double m = q * load.length0[k] * len / 12.0;
      moment[b] += m;
      moment[a] -= m;
    }
  }
}

}  // namespace lsma
