#include "lsma/fem/element_model.hpp"

#include "lsma/fem/andes_triangle.hpp"

namespace lsma {

int dofs_per_node(ElementModel m) { return has_rotation(m) ? 3 : 2; }

double consistent_edge_moment_factor(ElementModel m) {
  if (m == ElementModel::opt) return opt_alpha_b;
  return has_rotation(m) ? 1.0 : 0.0;
}

Matrix9d element_stiffness_3dof(ElementModel m, const Corners& c, const Eigen::Matrix3d& D,
                                double thickness) {
  if (m == ElementModel::lsma) return allman_stiffness(c, D, thickness);
  if (m == ElementModel::opt) return opt_stiffness(c, D, thickness);
  const Matrix6d k6 = cst_stiffness(c, D, thickness);
  Matrix9d k9 = Matrix9d::Zero();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) k9.block<2, 2>(3 * a, 3 * b) = k6.block<2, 2>(2 * a, 2 * b);
  return k9;
}

}  // namespace lsma
