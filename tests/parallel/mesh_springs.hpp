// The meshes the parallel tests cut, with their springs built here from the triangles' edges
// (sorted (i, j), i < j, as every lattice has them), independent of mapping/.
#pragma once

#include <algorithm>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "lsma/mesh/gmsh_reader.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma::test {

struct MeshSprings {
  std::string name;
  int n = 0;
  std::vector<std::array<int, 3>> tri;
  std::vector<int> i, j;  // springs
};

inline MeshSprings mesh_springs(std::string name, const TriMesh& mesh) {
  MeshSprings m{std::move(name), mesh.n_nodes(), mesh.tri, {}, {}};
  std::vector<std::pair<int, int>> edges;
  for (const auto& t : mesh.tri)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const auto& [a, b] : edges) {
    m.i.push_back(a);
    m.j.push_back(b);
  }
  return m;
}

/// A structured plate and the compact tension test's Gmsh mesh (unstructured, two materials).
inline std::vector<MeshSprings> test_meshes() {
  RectangleSpec spec;
  spec.lx = 0.3;
  spec.ly = 0.2;
  spec.nx = 30;
  spec.ny = 20;
  std::vector<MeshSprings> out;
  out.push_back(mesh_springs("plate 30x20", rectangle_mesh(spec)));
  out.push_back(mesh_springs("ct_coarse", read_gmsh(std::string(LSMA_SOURCE_DIR) +
                                                    "/examples/compact_tension/ct_coarse.msh")));
  return out;
}

}  // namespace lsma::test
