#include <gtest/gtest.h>

#include "lsma/fem/material.hpp"

namespace lsma {
namespace {

// Plane strain with (E, nu) is plane stress with E* = E/(1-nu^2), nu* = nu/(1-nu): an
// identity of elasticity independent of how either matrix is coded.
TEST(ElasticityMatrix, PlaneStrainEqualsPlaneStressWithEffectiveConstants) {
  for (double nu : {0.0, 0.18, 0.25, 0.33, 0.45}) {
    const double E = 36e9;
    const Eigen::Matrix3d strain = elasticity_matrix(E, nu, PlaneState::strain);
    const Eigen::Matrix3d stress =
        elasticity_matrix(E / (1 - nu * nu), nu / (1 - nu), PlaneState::stress);
    EXPECT_LT((strain - stress).norm(), 1e-12 * strain.norm()) << "nu = " << nu;
  }
}

TEST(ElasticityMatrix, ShearTermIsTheShearModulus) {
  const double E = 200e9, nu = 0.22;
  for (auto p : {PlaneState::stress, PlaneState::strain})
    EXPECT_NEAR(elasticity_matrix(E, nu, p)(2, 2), E / (2 * (1 + nu)), 1e-6);
}

TEST(PoissonRatio, PhysicalRangeDependsOnPlaneState) {
  EXPECT_TRUE(poisson_ratio_admissible(0.5, PlaneState::stress));
  EXPECT_FALSE(poisson_ratio_admissible(0.5, PlaneState::strain));
  EXPECT_FALSE(poisson_ratio_admissible(-1.0, PlaneState::stress));
  EXPECT_TRUE(poisson_ratio_admissible(-0.9, PlaneState::strain));
  EXPECT_FALSE(poisson_ratio_admissible(0.6, PlaneState::stress));
}

}  // namespace
}  // namespace lsma
