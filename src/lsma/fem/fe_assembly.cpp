#include "lsma/fem/fe_assembly.hpp"

#include "lsma/fem/andes_triangle.hpp"

namespace lsma {

Corners triangle_corners(const TriMesh& mesh, int e) {
  Corners c;
  for (int k = 0; k < 3; ++k) c[k] = {mesh.x[mesh.tri[e][k]], mesh.y[mesh.tri[e][k]]};
  return c;
}

Matrix9d triangle_stiffness_3dof(const TriMesh& mesh, const FeModel& fe, int e) {
  const Material& mat = fe.region_material.at(mesh.tri_region[e]);
  return element_stiffness_3dof(fe.model, triangle_corners(mesh, e),
                                elasticity_matrix(mat.E, mat.nu, fe.plane), fe.thickness);
}

Eigen::SparseMatrix<double> assemble_fe_stiffness(const TriMesh& mesh, const FeModel& fe) {
  const int nd = dofs_per_node(fe.model);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(mesh.n_tris()) * 81);
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    const Material& mat = fe.region_material.at(mesh.tri_region[e]);
    const Eigen::Matrix3d D = elasticity_matrix(mat.E, mat.nu, fe.plane);
    Corners c;
    for (int k = 0; k < 3; ++k) c[k] = {mesh.x[t[k]], mesh.y[t[k]]};
    if (!has_rotation(fe.model)) {
      const Matrix6d k6 = cst_stiffness(c, D, fe.thickness);
      for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
          trip.emplace_back(2 * t[a / 2] + a % 2, 2 * t[b / 2] + b % 2, k6(a, b));
    } else {
      const Matrix9d k9 = fe.model == ElementModel::opt ? opt_stiffness(c, D, fe.thickness)
                                                        : allman_stiffness(c, D, fe.thickness);
      for (int a = 0; a < 9; ++a)
        for (int b = 0; b < 9; ++b)
          trip.emplace_back(nd * t[a / 3] + a % 3, nd * t[b / 3] + b % 3, k9(a, b));
    }
  }
  Eigen::SparseMatrix<double> K(nd * mesh.n_nodes(), nd * mesh.n_nodes());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

}  // namespace lsma
