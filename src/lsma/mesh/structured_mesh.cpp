#include "lsma/mesh/structured_mesh.hpp"

#include "lsma/core/error.hpp"
#include "lsma/mesh/mesh_check.hpp"

namespace lsma {

TriMesh rectangle_mesh(const RectangleSpec& spec) {
  LSMA_REQUIRE(spec.nx >= 1 && spec.ny >= 1 && spec.lx > 0 && spec.ly > 0, "rectangle_mesh");
  TriMesh mesh;
  mesh.source = "rectangle";
  const int px = spec.nx + 1, py = spec.ny + 1;
  const auto id = [px](int i, int j) { return j * px + i; };
  for (int j = 0; j < py; ++j)
    for (int i = 0; i < px; ++i) {
      // Exact end coordinates: x0 + lx at i = nx, not an accumulated sum.
      mesh.x.push_back(spec.x0 + spec.lx * static_cast<double>(i) / spec.nx);
      mesh.y.push_back(spec.y0 + spec.ly * static_cast<double>(j) / spec.ny);
    }
  for (int j = 0; j < spec.ny; ++j)
    for (int i = 0; i < spec.nx; ++i) {
      const int p00 = id(i, j), p10 = id(i + 1, j), p11 = id(i + 1, j + 1), p01 = id(i, j + 1);
      switch (spec.diagonal) {
        case DiagonalPattern::one_way:
          mesh.tri.push_back({p00, p10, p11});
          mesh.tri.push_back({p00, p11, p01});
          break;
        case DiagonalPattern::alternating:
          if ((i + j) % 2 == 0) {
            mesh.tri.push_back({p00, p10, p11});
            mesh.tri.push_back({p00, p11, p01});
          } else {
            mesh.tri.push_back({p00, p10, p01});
            mesh.tri.push_back({p10, p11, p01});
          }
          break;
        case DiagonalPattern::crossed: {
          const int c = mesh.n_nodes();
          mesh.x.push_back(0.5 * (mesh.x[p00] + mesh.x[p11]));
          mesh.y.push_back(0.5 * (mesh.y[p00] + mesh.y[p11]));
          mesh.tri.push_back({p00, p10, c});
          mesh.tri.push_back({p10, p11, c});
          mesh.tri.push_back({p11, p01, c});
          mesh.tri.push_back({p01, p00, c});
          break;
        }
      }
    }
  mesh.tri_region.assign(mesh.tri.size(), 0);
  mesh.region_names = {""};
  auto& g = mesh.node_groups;
  for (int j = 0; j < py; ++j) {
    g["left"].push_back(id(0, j));
    g["right"].push_back(id(spec.nx, j));
  }
  for (int i = 0; i < px; ++i) {
    g["bottom"].push_back(id(i, 0));
    g["top"].push_back(id(i, spec.ny));
  }
  finalize_mesh(mesh);
  return mesh;
}

}  // namespace lsma
