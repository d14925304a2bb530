#include "lsma/bc/follower_load.hpp"

#include <cmath>

#include "lsma/mesh/boundary_edges.hpp"

namespace lsma {

FollowerLoad follower_load_on(const TriMesh& mesh, const Lattice& lat,
                              const std::vector<int>& nodes, double q) {
  std::vector<char> in_set(mesh.n_nodes(), 0);
  for (int a : nodes) in_set[a] = 1;
  FollowerLoad load;
  load.q = q;
  load.moment_factor = lat.edge_moment_factor;
  for (const auto& e : boundary_edges(mesh))
    if (in_set[e[0]] && in_set[e[1]]) {
      load.edges.push_back(e);
      load.length0.push_back(std::hypot(mesh.x[e[1]] - mesh.x[e[0]], mesh.y[e[1]] - mesh.y[e[0]]));
    }
  return load;
}

}  // namespace lsma
