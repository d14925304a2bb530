#include <gtest/gtest.h>

#include "element_test_util.hpp"
#include "lsma/fem/material.hpp"

namespace lsma {
namespace {

using test::general_triangle;

TEST(CstTriangle, IsSymmetricPositiveSemidefiniteOfRankThree) {
  const Corners c = general_triangle();
  const Matrix6d K = cst_stiffness(c, elasticity_matrix(70e9, 0.33, PlaneState::stress), 0.02);
  EXPECT_LT((K - K.transpose()).norm(), 1e-14 * K.norm());
  EXPECT_GT(test::min_eigenvalue_relative(K), -1e-12);
  EXPECT_EQ(test::numerical_rank(K), 3);
}

TEST(CstTriangle, RigidMotionsCarryNoEnergy) {
  const Corners c = general_triangle();
  const Matrix6d K = cst_stiffness(c, elasticity_matrix(70e9, 0.33, PlaneState::strain), 0.02);
  Eigen::Matrix<double, 6, 1> tx, ty, rot;
  for (int k = 0; k < 3; ++k) {
    tx.segment<2>(2 * k) << 1, 0;
    ty.segment<2>(2 * k) << 0, 1;
    rot.segment<2>(2 * k) << -c[k].y(), c[k].x();
  }
  for (const auto& m : {tx, ty, rot}) EXPECT_LT((K * m).norm(), 1e-12 * K.norm());
}

// The CST is the LST whose mid-side nodes follow the corners linearly: an independent
// route to the same matrix through lst_stiffness.
TEST(CstTriangle, EqualsLinearStrainTriangleWithLinearMidsides) {
  const Corners c = general_triangle();
  const Eigen::Matrix3d D = elasticity_matrix(150e9, 0.22, PlaneState::stress);
  Eigen::Matrix<double, 12, 6> T = Eigen::Matrix<double, 12, 6>::Zero();
  for (int k = 0; k < 6; ++k) T(k, k) = 1.0;
  for (int m = 0; m < 3; ++m)
    for (int d = 0; d < 2; ++d) {
      T(6 + 2 * m + d, 2 * m + d) = 0.5;
      T(6 + 2 * m + d, 2 * ((m + 1) % 3) + d) = 0.5;
    }
  const Matrix6d via_lst = T.transpose() * lst_stiffness(c, D, 0.3) * T;
  const Matrix6d K = cst_stiffness(c, D, 0.3);
  EXPECT_LT((via_lst - K).norm(), 1e-12 * K.norm());
}

// Energy of a constant strain eps: (1/2) eps^T D eps * t * A.
TEST(CstTriangle, ConstantStrainEnergyMatchesContinuum) {
  const Corners c = general_triangle();
  const Eigen::Matrix3d D = elasticity_matrix(36e9, 0.18, PlaneState::strain);
  const double t = 0.05;
  const double exx = 1e-3, eyy = -4e-4, gxy = 7e-4;
  Eigen::Matrix<double, 6, 1> d;
  for (int k = 0; k < 3; ++k)
    d.segment<2>(2 * k) << exx * c[k].x() + 0.5 * gxy * c[k].y(),
        0.5 * gxy * c[k].x() + eyy * c[k].y();
  const Eigen::Vector3d eps(exx, eyy, gxy);
  const double expected = 0.5 * eps.dot(D * eps) * t * triangle_area(c);
  const double energy = 0.5 * d.dot(cst_stiffness(c, D, t) * d);
  EXPECT_NEAR(energy, expected, 1e-12 * expected);
}

}  // namespace
}  // namespace lsma
