#include "lsma/mesh/node_sets.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lsma {

double mesh_diameter(const TriMesh& mesh) {
  if (mesh.x.empty()) return 0.0;
  const auto [xmin, xmax] = std::minmax_element(mesh.x.begin(), mesh.x.end());
  const auto [ymin, ymax] = std::minmax_element(mesh.y.begin(), mesh.y.end());
  return std::hypot(*xmax - *xmin, *ymax - *ymin);
}

std::vector<int> nodes_in_box(const TriMesh& mesh, double xmin, double ymin, double xmax,
                              double ymax) {
  const double tol = node_set_tolerance * mesh_diameter(mesh);
  std::vector<int> ids;
  for (int a = 0; a < mesh.n_nodes(); ++a)
    if (mesh.x[a] >= xmin - tol && mesh.x[a] <= xmax + tol && mesh.y[a] >= ymin - tol &&
        mesh.y[a] <= ymax + tol)
      ids.push_back(a);
  return ids;
}

int nearest_node(const TriMesh& mesh, double x, double y) {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < mesh.n_nodes(); ++a) {
    const double d2 = (mesh.x[a] - x) * (mesh.x[a] - x) + (mesh.y[a] - y) * (mesh.y[a] - y);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = a;
    }
  }
  return best;
}

}  // namespace lsma
