#include <gtest/gtest.h>

#include <cmath>

#include "lsma/verify/follower_study.hpp"

namespace lsma {
namespace {

// The follower-load cantilever on coarse lattices (the study itself uses 800 x 8 cells): the
// error against the elastica falls with refinement, and the end section turns as the
// elastica's does. Assertions against the elastica solved independently, not stored numbers.
TEST(FollowerStudy, LatticeApproachesTheElasticaWithRefinement) {
  FollowerCase coarse{200, 2, DiagonalPattern::alternating, {4.0, 8.0}};
  FollowerCase fine{400, 4, DiagonalPattern::alternating, {4.0, 8.0}};
  const auto a = run_follower(coarse), b = run_follower(fine);
  ASSERT_EQ(a.rows.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(b.rows[k].error_percent_of_l, 0.5 * a.rows[k].error_percent_of_l)
        << "q0 = " << a.rows[k].q0;
    EXPECT_LT(b.rows[k].error_percent_of_l, 2.0);
    EXPECT_NEAR(b.rows[k].tip_rotation, b.rows[k].ref_tip_rotation,
                0.05 * b.rows[k].ref_tip_rotation);
  }
}

// Felippa's OPT in the same lattice: within the 1 % of l already on the coarse
// lattice, its end section turning with the elastica, and its nodal phi the material
// rotation (unlike Allman's vertex rotation, which overshoots the section's).
TEST(FollowerStudy, OptOnACoarseLatticeFollowsTheElastica) {
  FollowerCase coarse{200, 2, DiagonalPattern::alternating, {4.0, 8.0}, ElementModel::opt};
  const auto a = run_follower(coarse);
  ASSERT_EQ(a.rows.size(), 2u);
  for (const auto& r : a.rows) {
    EXPECT_LT(r.error_percent_of_l, 1.0) << "q0 = " << r.q0;
    EXPECT_NEAR(r.tip_rotation, r.ref_tip_rotation, 0.01 * r.ref_tip_rotation);
    EXPECT_NEAR(r.tip_phi, r.tip_rotation, 0.01 * r.tip_rotation);
  }
}

}  // namespace
}  // namespace lsma
