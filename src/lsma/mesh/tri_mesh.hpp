// A 2D mesh of 3-node triangles: the geometry both the FE model and the lattice share.
// Every mesh node becomes a lattice point, every mesh edge a spring (docs/model.md §1, §4).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

namespace lsma {

struct TriMesh {
  std::vector<double> x;                  // node reference x [m], length n_nodes
  std::vector<double> y;                  // node reference y [m], length n_nodes
  std::vector<std::array<int, 3>> tri;    // corner node ids, counter-clockwise, length n_tris
  std::vector<int> tri_region;            // region id per triangle, index into region_names
  std::vector<std::string> region_names;  // material regions; a single "" region if unnamed
  // Named node sets carried by the mesh itself (Gmsh physical groups of any dimension;
  // for a 2D group, the nodes of its triangles). Node ids sorted and unique.
  std::map<std::string, std::vector<int>> node_groups;
  std::string source;  // file the mesh came from, for messages

  int n_nodes() const { return static_cast<int>(x.size()); }
  int n_tris() const { return static_cast<int>(tri.size()); }
  /// Signed area of triangle e (> 0 when counter-clockwise).
  double signed_area(int e) const {
    const auto& t = tri[e];
    return 0.5 *
           ((x[t[1]] - x[t[0]]) * (y[t[2]] - y[t[0]]) - (x[t[2]] - x[t[0]]) * (y[t[1]] - y[t[0]]));
  }
};

}  // namespace lsma
