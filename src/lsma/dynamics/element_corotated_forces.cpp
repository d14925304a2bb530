#include "lsma/dynamics/element_corotated_forces.hpp"

#include <utility>

namespace lsma {

ElementBlocks element_blocks(const TriMesh& mesh, const FeModel& fe, const Lattice& lat) {
  ElementBlocks eb;
  eb.tri = mesh.tri;
  eb.spring.resize(mesh.tri.size());
  const auto& sp = lat.springs;
  auto find = [&](int a, int b) {  // springs are sorted by (i, j), i < j
    if (a > b) std::swap(a, b);
    int lo = 0, hi = sp.size();
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (sp.i[mid] < a || (sp.i[mid] == a && sp.j[mid] < b)) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  };
  for (int e = 0; e < mesh.n_tris(); ++e)
    for (int k = 0; k < 3; ++k) eb.spring[e][k] = find(mesh.tri[e][k], mesh.tri[e][(k + 1) % 3]);
  sync_broken_edges(eb, lat);
  eb.block.assign(54 * mesh.tri.size(), 0.0);
  static constexpr int pairs[6][2] = {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}};
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    const Material& mat = fe.region_material.at(mesh.tri_region[e]);
    Corners c;
    for (int k = 0; k < 3; ++k) c[k] = {mesh.x[t[k]], mesh.y[t[k]]};
    const Matrix9d ke = element_stiffness_3dof(fe.model, c, elasticity_matrix(mat.E, mat.nu, fe.plane), fe.thickness);
    for (int k = 0; k < 6; ++k)
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          eb.block[54 * e + 9 * k + 3 * p + q] = -ke(3 * pairs[k][0] + p, 3 * pairs[k][1] + q);
  }
  return eb;
}

void sync_broken_edges(ElementBlocks& eb, const Lattice& lat) {
  eb.broken.assign(3 * eb.tri.size(), 0);
  for (std::size_t e = 0; e < eb.tri.size(); ++e)
    for (int k = 0; k < 3; ++k)
      eb.broken[3 * e + k] = lat.springs.state[eb.spring[e][k]] != SpringState::intact ? 1 : 0;
}

}  // namespace lsma
