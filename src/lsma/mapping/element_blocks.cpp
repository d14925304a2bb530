#include "lsma/mapping/element_blocks.hpp"

#include <algorithm>
#include <utility>

#include "lsma/core/error.hpp"
#include "lsma/forces/element_corotated_forces.hpp"

namespace lsma {

ElementBlocks element_blocks(const TriMesh& mesh, const FeModel& fe, const Lattice& lat) {
  if (!lat.springs_from_triangles)
    throw InputError(
        "the Born model's springs are not made of triangle blocks (no fracture, no element "
        "co-rotation): use lsma, opt or cst");
  ElementBlocks eb;
  eb.tri = mesh.tri;
  eb.phi_offsets = lat.node_frame_forces;
  eb.spring.resize(mesh.tri.size());
  const auto& sp = lat.springs;
  auto find = [&](int a, int b) {  // springs are sorted by (i, j), i < j
    if (a > b) std::swap(a, b);
    int lo = 0, hi = sp.size();
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (sp.i[mid] < a || (sp.i[mid] == a && sp.j[mid] < b))
        lo = mid + 1;
      else
        hi = mid;
    }
    return lo;
  };
  for (int e = 0; e < mesh.n_tris(); ++e)
    for (int k = 0; k < 3; ++k) eb.spring[e][k] = find(mesh.tri[e][k], mesh.tri[e][(k + 1) % 3]);
  sync_broken_edges(eb, lat);
  eb.block.assign(54 * mesh.tri.size(), 0.0);
  static constexpr int pairs[6][2] = {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}};
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const Matrix9d ke = triangle_stiffness_3dof(mesh, fe, e);
    for (int k = 0; k < 6; ++k)
      for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
          eb.block[54 * e + 9 * k + 3 * p + q] = -ke(3 * pairs[k][0] + p, 3 * pairs[k][1] + q);
  }
  return eb;
}

void add_element_blocks(const TriMesh& mesh, const FeModel& fe, Lattice& lat) {
  lat.elements = element_blocks(mesh, fe, lat);
}

}  // namespace lsma
