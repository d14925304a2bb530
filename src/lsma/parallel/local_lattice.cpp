#include "lsma/parallel/local_lattice.hpp"

#include "lsma/core/error.hpp"

namespace lsma {

namespace {

// The local index of each owned point, -1 elsewhere (ghosts included: they carry no loads).
std::vector<int> owned_index(const RankPart& part, int n) {
  std::vector<int> index(static_cast<std::size_t>(n), -1);
  for (int a : part.owned) index[a] = part.local_index(a);
  return index;
}

}  // namespace

Lattice local_lattice(const Lattice& global, const RankPart& part) {
  LSMA_REQUIRE(global.elements.empty(),
               "local_lattice: the triangles' blocks are not cut (no fracture or element "
               "co-rotation in a distributed run yet)");
  Lattice lat;
  const auto& gn = global.nodes;
  const int n = static_cast<int>(part.local.size());
  lat.nodes.resize(n);
  std::vector<int> local(static_cast<std::size_t>(global.n_nodes()), -1);
  for (int l = 0; l < n; ++l) {
    const int a = part.local[l];
    local[a] = l;
    lat.nodes.x0[l] = gn.x0[a];
    lat.nodes.y0[l] = gn.y0[a];
    lat.nodes.u[l] = gn.u[a];
    lat.nodes.v[l] = gn.v[a];
    lat.nodes.phi[l] = gn.phi[a];
    lat.nodes.mass[l] = gn.mass[a];
    lat.nodes.inertia[l] = gn.inertia[a];
    lat.nodes.fixed[l] = gn.fixed[a];
  }
  const auto& gs = global.springs;
  const int m = static_cast<int>(part.springs.size());
  lat.springs.resize(m);
  const bool weights = !gs.frame_weight.empty();
  if (weights) lat.springs.frame_weight.assign(m, 0.0);
  for (int l = 0; l < m; ++l) {
    const int s = part.springs[l];
    lat.springs.i[l] = local[gs.i[s]];
    lat.springs.j[l] = local[gs.j[s]];
    LSMA_REQUIRE(lat.springs.i[l] >= 0 && lat.springs.j[l] >= 0,
                 "local_lattice: a spring's end is neither owned nor a ghost");
    for (int c = 0; c < 9; ++c)
      lat.springs.block[9 * static_cast<std::size_t>(l) + c] =
          gs.block[9 * static_cast<std::size_t>(s) + c];
    lat.springs.length0[l] = gs.length0[s];
    lat.springs.region[l] = gs.region[s];
    lat.springs.on_interface[l] = gs.on_interface[s];
    lat.springs.state[l] = gs.state[s];
    if (weights) lat.springs.frame_weight[l] = gs.frame_weight[s];
  }
  lat.dofs_per_node = global.dofs_per_node;
  lat.node_frame_forces = global.node_frame_forces;
  lat.edge_moment_factor = global.edge_moment_factor;
  lat.springs_from_triangles = global.springs_from_triangles;
  lat.build_adjacency();
  return lat;
}

TriMesh local_mesh(const TriMesh& global, const RankPart& part) {
  TriMesh mesh;
  mesh.source = global.source;
  mesh.region_names = global.region_names;
  for (int a : part.local) {
    mesh.x.push_back(global.x[a]);
    mesh.y.push_back(global.y[a]);
  }
  for (int e : part.triangles) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      t[k] = part.local_index(global.tri[e][k]);
      LSMA_REQUIRE(t[k] >= 0, "local_mesh: a corner of a local triangle is not local");
    }
    mesh.tri.push_back(t);
    mesh.tri_region.push_back(global.tri_region[e]);
  }
  return mesh;
}

std::vector<double> local_spring_values(const std::vector<double>& global, const RankPart& part) {
  std::vector<double> out;
  out.reserve(part.springs.size());
  for (int s : part.springs) out.push_back(global[s]);
  return out;
}

std::vector<TimedLoad> local_loads(const std::vector<TimedLoad>& global, const RankPart& part) {
  const int n = part.local.empty() ? 0 : part.local.back() + 1;
  const std::vector<int> index = owned_index(part, n);
  std::vector<TimedLoad> out;
  for (const TimedLoad& g : global) {
    TimedLoad l;
    l.fn = g.fn;
    for (std::size_t k = 0; k < g.node.size(); ++k) {
      const int a = g.node[k];
      if (a >= n || index[a] < 0) continue;
      l.node.push_back(index[a]);
      l.fx.push_back(g.fx[k]);
      l.fy.push_back(g.fy[k]);
      if (k < g.moment.size()) l.moment.push_back(g.moment[k]);
    }
    out.push_back(std::move(l));
  }
  return out;
}

std::vector<PrescribedMotion> local_motions(const std::vector<PrescribedMotion>& global,
                                            const RankPart& part) {
  const int n = part.local.empty() ? 0 : part.local.back() + 1;
  const std::vector<int> index = owned_index(part, n);
  std::vector<PrescribedMotion> out;
  for (const PrescribedMotion& g : global) {
    PrescribedMotion m = g;
    m.nodes.clear();
    for (int a : g.nodes)
      if (a < n && index[a] >= 0) m.nodes.push_back(index[a]);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace lsma
