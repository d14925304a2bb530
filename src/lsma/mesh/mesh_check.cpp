#include "lsma/mesh/mesh_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"

namespace lsma {
namespace {

// Ids in messages are 1-based positions (triangle k = mesh.tri[k-1], node k = mesh.x[k-1]);
// readers number nodes and triangles in file order, and coordinates are given as well so a
// user can find the spot whatever numbering their mesher uses.
[[noreturn]] void fail(const TriMesh& mesh, const std::string& what) {
  throw InputError(mesh.source + ": " + what);
}

std::string pos_str(const TriMesh& mesh, int v) {
  std::ostringstream s;
  s.precision(10);
  s << "(" << mesh.x[v] << ", " << mesh.y[v] << ")";
  return s.str();
}

std::string node_str(const TriMesh& mesh, int v) {
  return "node " + std::to_string(v + 1) + " at " + pos_str(mesh, v);
}

void check_corner_ids(const TriMesh& mesh) {
  const int n = mesh.n_nodes();
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= n) {
        fail(mesh, "triangle " + std::to_string(e + 1) + " (1-based) has corner node id " +
                       std::to_string(t[k]) + " (0-based), outside 0.." + std::to_string(n - 1));
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      fail(mesh, "triangle " + std::to_string(e + 1) + " (1-based) uses a node twice: corners " +
                     std::to_string(t[0] + 1) + ", " + std::to_string(t[1] + 1) + ", " +
                     std::to_string(t[2] + 1) + " (1-based node ids)");
    }
  }
}

void check_all_nodes_used(const TriMesh& mesh) {
  std::vector<char> used(mesh.x.size(), 0);
  for (const auto& t : mesh.tri) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  for (int v = 0; v < mesh.n_nodes(); ++v) {
    if (!used[v]) {
      // An isolated node would become a lattice point with no spring: a singular system.
      fail(mesh, node_str(mesh, v) + " belongs to no triangle (1-based node id)");
    }
  }
}

// Finds two nodes closer than tol with a grid of cells of size tol, sorted by cell: a
// near-duplicate of a node can only sit in its own or a neighbouring cell. Sorting by x
// alone degrades to O(n^2) on structured meshes, where whole columns share one x.
void check_no_duplicate_nodes(const TriMesh& mesh, double xmin, double ymin, double tol) {
  struct Cell {
    std::int64_t cx, cy;
    int node;
  };
  const int n = mesh.n_nodes();
  std::vector<Cell> cells(n);
  for (int v = 0; v < n; ++v) {
    cells[v] = {static_cast<std::int64_t>(std::floor((mesh.x[v] - xmin) / tol)),
                static_cast<std::int64_t>(std::floor((mesh.y[v] - ymin) / tol)), v};
  }
  const auto less = [](const Cell& a, const Cell& b) {
    return a.cx != b.cx ? a.cx < b.cx : a.cy != b.cy ? a.cy < b.cy : a.node < b.node;
  };
  std::sort(cells.begin(), cells.end(), less);
  const double tol2 = tol * tol;
  for (const Cell& c : cells) {
    // Own cell and the half of the neighbours that sort after it: each pair is seen once.
    const std::int64_t nb[5][2] = {{0, 0}, {0, 1}, {1, -1}, {1, 0}, {1, 1}};
    for (const auto& d : nb) {
      const Cell key{c.cx + d[0], c.cy + d[1], std::numeric_limits<int>::min()};
      for (auto it = std::lower_bound(cells.begin(), cells.end(), key, less);
           it != cells.end() && it->cx == key.cx && it->cy == key.cy; ++it) {
        if (it->node == c.node || (d[0] == 0 && d[1] == 0 && it->node < c.node)) continue;
        const double dx = mesh.x[it->node] - mesh.x[c.node];
        const double dy = mesh.y[it->node] - mesh.y[c.node];
        if (dx * dx + dy * dy <= tol2) {
          const int a = std::min(c.node, it->node), b = std::max(c.node, it->node);
          fail(mesh, "nodes " + std::to_string(a + 1) + " and " + std::to_string(b + 1) +
                         " (1-based) are both at " + pos_str(mesh, a) +
                         ": duplicate nodes leave the mesh unconnected there");
        }
      }
    }
  }
}

// Checks how each edge is shared: at most two triangles, and (both now counter-clockwise)
// traversed in opposite directions by the two, i.e. the triangles lie on opposite sides.
void check_edges(const TriMesh& mesh) {
  struct HalfEdge {
    int lo, hi;  // node ids, lo < hi
    int tri;
    bool forward;  // triangle runs lo -> hi
  };
  std::vector<HalfEdge> edges;
  edges.reserve(3 * mesh.tri.size());
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), e, a < b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& p, const HalfEdge& q) {
    return p.lo != q.lo ? p.lo < q.lo : p.hi != q.hi ? p.hi < q.hi : p.tri < q.tri;
  });
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::string edge = "the edge between nodes " + std::to_string(edges[i].lo + 1) + " and " +
                             std::to_string(edges[i].hi + 1) + " (1-based)";
    if (j - i > 2) {
      std::string tris;
      for (std::size_t k = i; k < j; ++k) {
        tris += (k == i ? "" : ", ") + std::to_string(edges[k].tri + 1);
      }
      fail(mesh, edge + " is shared by " + std::to_string(j - i) + " triangles (" + tris +
                     ", 1-based); an edge may border at most two (non-manifold mesh)");
    }
    if (j - i == 2 && edges[i].forward == edges[i + 1].forward) {
      fail(mesh, "triangles " + std::to_string(edges[i].tri + 1) + " and " +
                     std::to_string(edges[i + 1].tri + 1) +
                     " (1-based) overlap: both lie on "
                     "the same side of " +
                     edge + " (the mesh folds over)");
    }
    i = j;
  }
}

}  // namespace

void finalize_mesh(TriMesh& mesh) {
  LSMA_REQUIRE(mesh.x.size() == mesh.y.size(), "finalize_mesh: x and y differ in length");
  LSMA_REQUIRE(mesh.tri_region.empty() || mesh.tri_region.size() == mesh.tri.size(),
               "finalize_mesh: one region per triangle");
  if (mesh.tri.empty()) fail(mesh, "the mesh has no triangles");
  for (int v = 0; v < mesh.n_nodes(); ++v) {
    if (!std::isfinite(mesh.x[v]) || !std::isfinite(mesh.y[v])) {
      fail(mesh, node_str(mesh, v) + " has a coordinate that is not a finite number (1-based)");
    }
  }
  check_corner_ids(mesh);
  check_all_nodes_used(mesh);

  const auto [xmin, xmax] = std::minmax_element(mesh.x.begin(), mesh.x.end());
  const auto [ymin, ymax] = std::minmax_element(mesh.y.begin(), mesh.y.end());
  const double h = std::hypot(*xmax - *xmin, *ymax - *ymin);
  if (h == 0.0) {
    fail(mesh, "all " + std::to_string(mesh.n_nodes()) + " nodes are at one position " +
                   pos_str(mesh, 0));
  }
  // Duplicates first: a doubled node usually also makes a degenerate triangle, and the
  // doubled node is the cause to report.
  check_no_duplicate_nodes(mesh, *xmin, *ymin, 1e-10 * h);

  const double min_area = 1e-12 * h * h;
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const double a = mesh.signed_area(e);
    if (!(std::abs(a) > min_area)) {
      const auto& t = mesh.tri[e];
      fail(mesh, "triangle " + std::to_string(e + 1) + " has zero area; corners (1-based ids) " +
                     node_str(mesh, t[0]) + ", " + node_str(mesh, t[1]) + ", " +
                     node_str(mesh, t[2]));
    }
    if (a < 0.0) std::swap(mesh.tri[e][1], mesh.tri[e][2]);
  }
  check_edges(mesh);

  if (mesh.tri_region.empty()) {
    mesh.tri_region.assign(mesh.tri.size(), 0);
    mesh.region_names = {""};
  }
  LSMA_REQUIRE(
      std::all_of(mesh.tri_region.begin(), mesh.tri_region.end(),
                  [&](int r) { return r >= 0 && r < static_cast<int>(mesh.region_names.size()); }),
      "finalize_mesh: a triangle's region has no name");
}

}  // namespace lsma
