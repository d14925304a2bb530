#include <gtest/gtest.h>

#include <cmath>

#include "element_test_util.hpp"
#include "lsma/fem/fe_assembly.hpp"
#include "lsma/fem/material.hpp"

namespace lsma {
namespace {

using test::general_triangle;

Matrix9d reference_element() {
  return allman_stiffness(general_triangle(), elasticity_matrix(70e9, 0.33, PlaneState::stress),
                          0.01);
}

TEST(AllmanTriangle, IsSymmetric) {
  const Matrix9d K = reference_element();
  EXPECT_LT((K - K.transpose()).norm(), 1e-14 * K.norm());
}

TEST(AllmanTriangle, IsPositiveSemidefinite) {
  for (auto p : {PlaneState::stress, PlaneState::strain}) {
    const Matrix9d K = allman_stiffness(general_triangle(), elasticity_matrix(70e9, 0.33, p), 0.01);
    EXPECT_GT(test::min_eigenvalue_relative(K), -1e-12);
  }
}

TEST(AllmanTriangle, HasRankFive) { EXPECT_EQ(test::numerical_rank(reference_element()), 5); }

TEST(AllmanTriangle, TranslationsRigidRotationAndEqualRotationAreZeroEnergyModes) {
  const Corners c = general_triangle();
  const Matrix9d K = reference_element();
  const double scale = K.norm();
  EXPECT_LT(test::rigid_mode_residual(c, K), 1e-12);
  EXPECT_LT((K * test::mode_equal_rotation()).norm(), 1e-12 * scale);
  // ... and these four span the whole null space (rank 5 of 9), so a rotation of the
  // corners alone without phi is not a zero-energy mode once phi differs between corners.
  Eigen::Matrix<double, 9, 1> bend = Eigen::Matrix<double, 9, 1>::Zero();
  bend[2] = 1.0;
  EXPECT_GT(bend.dot(K * bend), 1e-6 * scale);
}

// docs/model.md §3.2: for u = 0, v = c x^2 on an x-aligned edge, the mid-side value is exact with
// phi_k = dv/dx = 2 c x_k. This fixes the sign convention of phi (counter-clockwise).
TEST(AllmanTriangle, MidsideReconstructionIsExactForParabolaWithPhiAsSlope) {
  const Corners c = {Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(2.1, 0.0),
                     Eigen::Vector2d(0.9, 1.4)};
  const double k = 0.7;
  Eigen::Matrix<double, 9, 1> d = Eigen::Matrix<double, 9, 1>::Zero();
  for (int n = 0; n < 3; ++n) {
    d[3 * n + 1] = k * c[n].x() * c[n].x();
    d[3 * n + 2] = 2 * k * c[n].x();
  }
  const Eigen::Matrix<double, 12, 1> lst = allman_transform(c) * d;
  const double xm = 0.5 * (c[0].x() + c[1].x());
  EXPECT_NEAR(lst[6], 0.0, 1e-15);          // u of mid(1-2)
  EXPECT_NEAR(lst[7], k * xm * xm, 1e-14);  // v of mid(1-2)
  // With the opposite sign convention the mid-side value would be off by c L^2 / 2.
}

// Constant-strain patch test on a distorted patch: boundary nodes follow a linear field
// (phi = its rotation), the interior node, solved for, must follow it exactly.
TEST(AllmanTriangle, PassesConstantStrainPatchTest) {
  EXPECT_LT(test::patch_test_interior_error(ElementModel::lsma, PlaneState::strain), 1e-10);
}

TEST(AllmanTriangle, ConstantStrainEnergyMatchesContinuum) {
  EXPECT_LT(test::constant_strain_energy_error(allman_stiffness, PlaneState::strain), 1e-11);
}

// Independent check of K9 = T^T K12 T: integrate the explicit displacement field of
// docs/model.md §3.2, u = sum L_k u_k + 1/2 sum_edges L_a L_b dy (phi_b - phi_a),
//      v = sum L_k v_k - 1/2 sum_edges L_a L_b dx (phi_b - phi_a),
// with area coordinates from an inverted affine map and a collapsed (Duffy) 4x4
// Gauss-Legendre rule, neither of which the element code uses.
TEST(AllmanTriangle, EqualsNumericalIntegrationOfExplicitField) {
  const Corners c = general_triangle();
  const Eigen::Matrix3d D = elasticity_matrix(210e9, 0.25, PlaneState::stress);
  const double t = 0.015;
  Eigen::Matrix3d A;
  A << 1, 1, 1, c[0].x(), c[1].x(), c[2].x(), c[0].y(), c[1].y(), c[2].y();
  const Eigen::Matrix3d Ainv = A.inverse();  // L = Ainv * (1, x, y)
  Eigen::Vector3d dLdx = Ainv.col(1), dLdy = Ainv.col(2);
  const double area = std::abs(A.determinant()) / 2.0;
  const double gp[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                        0.9305681557970263};
  const double gw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                        0.1739274225687269};
  Matrix9d K = Matrix9d::Zero();
  for (int p = 0; p < 4; ++p)
    for (int q = 0; q < 4; ++q) {
      const double xi = gp[p], eta = gp[q];
      const Eigen::Vector3d L(1 - xi, xi * (1 - eta), xi * eta);
      const double w = gw[p] * gw[q] * 2.0 * area * xi;  // dA = 2A xi dxi deta
      Eigen::Matrix<double, 3, 9> B = Eigen::Matrix<double, 3, 9>::Zero();
      for (int k = 0; k < 3; ++k) {  // linear part
        B(0, 3 * k) = dLdx[k];
        B(1, 3 * k + 1) = dLdy[k];
        B(2, 3 * k) = dLdy[k];
        B(2, 3 * k + 1) = dLdx[k];
      }
      for (int e = 0; e < 3; ++e) {  // edge a->b bubble: g = L_a L_b / 2
        const int a = e, b = (e + 1) % 3;
        const double dx = c[b].x() - c[a].x(), dy = c[b].y() - c[a].y();
        const double gx = 0.5 * (dLdx[a] * L[b] + L[a] * dLdx[b]);
        const double gy = 0.5 * (dLdy[a] * L[b] + L[a] * dLdy[b]);
        // u += g dy (phi_b - phi_a), v -= g dx (phi_b - phi_a)
        for (int side : {a, b}) {
          const double sgn = side == b ? 1.0 : -1.0;
          const int col = 3 * side + 2;
          B(0, col) += sgn * gx * dy;
          B(1, col) += -sgn * gy * dx;
          B(2, col) += sgn * (gy * dy - gx * dx);
        }
      }
      K += w * t * B.transpose() * D * B;
    }
  const Matrix9d K9 = allman_stiffness(c, D, t);
  EXPECT_LT((K - K9).norm(), 1e-12 * K9.norm());
}

}  // namespace
}  // namespace lsma
