#include "lsma/parallel/local_lattice.hpp"

#include <algorithm>
#include <array>
#include <iterator>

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

std::vector<int> local_springs(const RankPart& part, bool ghost_edges) {
  if (!ghost_edges) return part.springs;
  std::vector<int> out;
  out.reserve(part.springs.size() + part.ghost_edge_springs.size());
  std::merge(part.springs.begin(), part.springs.end(), part.ghost_edge_springs.begin(),
             part.ghost_edge_springs.end(), std::back_inserter(out));
  return out;
}

Lattice local_lattice(const Lattice& global, const RankPart& part,
                      const std::vector<int>& springs) {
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
  const int m = static_cast<int>(springs.size());
  lat.springs.resize(m);
  const bool weights = !gs.frame_weight.empty();
  if (weights) lat.springs.frame_weight.assign(m, 0.0);
  for (int l = 0; l < m; ++l) {
    const int s = springs[l];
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

  // The triangles with an owned corner, with their blocks, in increasing global id.
  const ElementBlocks& ge = global.elements;
  if (!ge.empty()) {
    ElementBlocks& le = lat.elements;
    le.phi_offsets = ge.phi_offsets;
    auto local_spring = [&](int s) {
      const auto it = std::lower_bound(springs.begin(), springs.end(), s);
      LSMA_REQUIRE(it != springs.end() && *it == s,
                   "local_lattice: a spring of a local triangle is not in the local lattice");
      return static_cast<int>(it - springs.begin());
    };
    for (int e : part.triangles) {
      std::array<int, 3> t{}, sp{};
      for (int k = 0; k < 3; ++k) {
        t[k] = local[ge.tri[e][k]];
        LSMA_REQUIRE(t[k] >= 0, "local_lattice: a corner of a local triangle is not local");
        sp[k] = local_spring(ge.spring[e][k]);
      }
      le.tri.push_back(t);
      le.spring.push_back(sp);
      le.block.insert(le.block.end(), ge.block.begin() + 54 * static_cast<std::ptrdiff_t>(e),
                      ge.block.begin() + 54 * static_cast<std::ptrdiff_t>(e + 1));
      if (!ge.broken.empty())
        le.broken.insert(le.broken.end(), ge.broken.begin() + 3 * static_cast<std::ptrdiff_t>(e),
                         ge.broken.begin() + 3 * static_cast<std::ptrdiff_t>(e + 1));
    }
  }
  return lat;
}

TriMesh local_mesh(const TriMesh& global, const RankPart& part, bool all_local_corners) {
  TriMesh mesh;
  mesh.source = global.source;
  mesh.region_names = global.region_names;
  for (int a : part.local) {
    mesh.x.push_back(global.x[a]);
    mesh.y.push_back(global.y[a]);
  }
  auto add = [&](int e) {
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) t[k] = part.local_index(global.tri[e][k]);
    if (all_local_corners && std::min({t[0], t[1], t[2]}) < 0) return;
    LSMA_REQUIRE(std::min({t[0], t[1], t[2]}) >= 0,
                 "local_mesh: a corner of a local triangle is not local");
    mesh.tri.push_back(t);
    mesh.tri_region.push_back(global.tri_region[e]);
  };
  if (all_local_corners)
    for (int e = 0; e < global.n_tris(); ++e) add(e);
  else
    for (int e : part.triangles) add(e);
  return mesh;
}

std::vector<double> local_spring_values(const std::vector<double>& global,
                                        const std::vector<int>& springs) {
  std::vector<double> out;
  out.reserve(springs.size());
  for (int s : springs) out.push_back(global[s]);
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
