#include "lsma/bc/boundary_conditions.hpp"

#include <algorithm>
#include <cmath>

#include "lsma/bc/edge_load.hpp"
#include "lsma/mesh/boundary_edges.hpp"

namespace lsma {

void add_support(BoundaryConditions& bc, const std::vector<int>& nodes, int dof, double value) {
  for (int a : nodes) {
    auto it = std::find_if(bc.prescribed.begin(), bc.prescribed.end(),
                           [&](const PrescribedDof& p) { return p.node == a && p.dof == dof; });
    if (it != bc.prescribed.end())
      it->value = value;
    else
      bc.prescribed.push_back({a, dof, value});
  }
}

void add_total_load(BoundaryConditions& bc, const std::vector<int>& nodes, double fx, double fy,
                    double moment) {
  if (nodes.empty()) return;
  const double w = 1.0 / static_cast<double>(nodes.size());
  add_nodal_load(bc, nodes, fx * w, fy * w, moment * w);
}

void add_nodal_load(BoundaryConditions& bc, const std::vector<int>& nodes, double fx, double fy,
                    double moment) {
  for (int a : nodes) {
    bc.fx[a] += fx;
    bc.fy[a] += fy;
    bc.moment[a] += moment;
  }
}

int add_edge_traction(BoundaryConditions& bc, const TriMesh& mesh, const Lattice& lat,
                      const std::vector<int>& nodes, double tx, double ty, double thickness) {
  std::vector<char> in_set(mesh.n_nodes(), 0);
  for (int a : nodes) in_set[a] = 1;
  int count = 0;
  for (const auto& [a, b] : boundary_edges(mesh)) {
    if (!in_set[a] || !in_set[b]) continue;
    const double dx = mesh.x[b] - mesh.x[a], dy = mesh.y[b] - mesh.y[a];
    const double tl = thickness * std::hypot(dx, dy);  // the edge's force per unit traction
    add_consistent_edge_load(a, b, tl * tx, tl * ty, tl * (tx * dy - ty * dx),
                             lat.edge_moment_factor, bc.fx.data(), bc.fy.data(), bc.moment.data());
    ++count;
  }
  return count;
}

}  // namespace lsma
