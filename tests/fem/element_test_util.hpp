// Shared helpers of the element tests.
#pragma once

#include <Eigen/Dense>

#include "lsma/fem/elements.hpp"

namespace lsma::test {

// A deliberately general triangle (no edge parallel to an axis, unequal sides), CCW.
inline Corners general_triangle() { return {Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(1.3, 0.15), Eigen::Vector2d(0.45, 0.9)}; }

// Rigid modes of 3-DOF-per-node vectors on the given corners.
inline Eigen::Matrix<double, 9, 1> mode_translation(int axis) {
  Eigen::Matrix<double, 9, 1> d = Eigen::Matrix<double, 9, 1>::Zero();
  for (int k = 0; k < 3; ++k) d[3 * k + axis] = 1.0;
  return d;
}
inline Eigen::Matrix<double, 9, 1> mode_rigid_rotation(const Corners& c, double theta) {
  Eigen::Matrix<double, 9, 1> d;
  for (int k = 0; k < 3; ++k) d.segment<3>(3 * k) << -theta * c[k].y(), theta * c[k].x(), theta;
  return d;
}
inline Eigen::Matrix<double, 9, 1> mode_equal_rotation() {
  Eigen::Matrix<double, 9, 1> d = Eigen::Matrix<double, 9, 1>::Zero();
  for (int k = 0; k < 3; ++k) d[3 * k + 2] = 1.0;
  return d;
}

inline int numerical_rank(const Eigen::MatrixXd& K) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K);
  const double tol = 1e-10 * es.eigenvalues().cwiseAbs().maxCoeff();
  int r = 0;
  for (int k = 0; k < es.eigenvalues().size(); ++k) r += es.eigenvalues()[k] > tol;
  return r;
}

inline double min_eigenvalue_relative(const Eigen::MatrixXd& K) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(K);
  return es.eigenvalues().minCoeff() / es.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace lsma::test
