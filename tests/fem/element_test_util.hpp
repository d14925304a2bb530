// Shared helpers of the element tests.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "lsma/fem/elements.hpp"
#include "lsma/fem/fe_assembly.hpp"
#include "lsma/fem/material.hpp"

namespace lsma::test {

// A deliberately general triangle (no edge parallel to an axis, unequal sides), CCW.
inline Corners general_triangle() {
  return {Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(1.3, 0.15), Eigen::Vector2d(0.45, 0.9)};
}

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

// max over the two translations and the rigid rotation (phi = theta) of |K d| / |K|.
inline double rigid_mode_residual(const Corners& c, const Eigen::Matrix<double, 9, 9>& K) {
  const double r = std::max((K * mode_translation(0)).norm(), (K * mode_translation(1)).norm());
  return std::max(r, (K * mode_rigid_rotation(c, 0.3)).norm()) / K.norm();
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

// Relative error of the element's energy, 1/2 d^T K d, against the continuum's for a linear
// field with phi = its rotation (constant strain). element(c, D, t) -> Matrix9d.
template <class Element>
double constant_strain_energy_error(Element element, PlaneState plane) {
  const Corners c = general_triangle();
  const Eigen::Matrix3d D = elasticity_matrix(120e9, 0.32, plane);
  const double t = 0.2, exx = 3e-4, eyy = -1e-4, gxy = 5e-4, omega = 2e-4;
  Eigen::Matrix<double, 9, 1> d;
  for (int k = 0; k < 3; ++k)
    d.segment<3>(3 * k) << exx * c[k].x() + (0.5 * gxy - omega) * c[k].y(),
        (0.5 * gxy + omega) * c[k].x() + eyy * c[k].y(), omega;
  const Eigen::Vector3d eps(exx, eyy, gxy);
  const double expected = 0.5 * eps.dot(D * eps) * t * triangle_area(c);
  return std::abs(0.5 * d.dot(element(c, D, t) * d) - expected) / expected;
}

// Constant-strain patch test on a distorted patch of four triangles around one interior
// node: the boundary follows a linear field (phi = its rotation); returns the relative error
// of the interior node's (u, v, phi) solved for.
inline double patch_test_interior_error(ElementModel model, PlaneState plane) {
  TriMesh mesh;
  mesh.x = {0.0, 2.0, 2.3, -0.2, 0.9};
  mesh.y = {0.0, -0.3, 1.8, 1.5, 0.7};
  mesh.tri = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
  mesh.tri_region.assign(4, 0);
  mesh.region_names = {""};
  FeModel fe;
  fe.model = model;
  fe.plane = plane;
  fe.thickness = 0.1;
  fe.region_material = {Material{"m", 36e9, 0.18, 2400}};
  const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_fe_stiffness(mesh, fe));
  // u = a0 + a1 x + a2 y, v = b0 + b1 x + b2 y; rotation omega = (b1 - a2)/2.
  const double a0 = 1e-3, a1 = 2e-4, a2 = -3e-4, b0 = -5e-4, b1 = 6e-4, b2 = 1e-4;
  const double omega = 0.5 * (b1 - a2);
  Eigen::VectorXd exact(15);
  for (int n = 0; n < 5; ++n)
    exact.segment<3>(3 * n) << a0 + a1 * mesh.x[n] + a2 * mesh.y[n],
        b0 + b1 * mesh.x[n] + b2 * mesh.y[n], omega;
  const Eigen::Matrix3d Kii = K.block<3, 3>(12, 12);
  const Eigen::Vector3d rhs = -K.block(12, 0, 3, 12) * exact.head(12);
  const Eigen::Vector3d interior = Kii.ldlt().solve(rhs);
  return (interior - exact.tail<3>()).norm() / exact.tail<3>().norm();
}

}  // namespace lsma::test
