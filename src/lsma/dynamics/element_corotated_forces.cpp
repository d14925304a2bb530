#include "lsma/dynamics/element_corotated_forces.hpp"

namespace lsma {

ElementBlocks element_blocks(const TriMesh& mesh, const FeModel& fe) {
  ElementBlocks eb;
  eb.tri = mesh.tri;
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

}  // namespace lsma
