#include <gtest/gtest.h>

#include <cmath>

#include "lsma/verify/elastica.hpp"

namespace lsma {
namespace {

// Small loads: the follower load is a transverse uniform load, tip deflection q l^4/(8 EI),
// i.e. y(1) = q0/8, tip rotation q0/6, and the tip moves back by O(q0^2).
TEST(FollowerElastica, SmallLoadLimitIsTheLinearCantilever) {
  const auto e = follower_elastica({1e-3}).at(0);
  EXPECT_NEAR(e.tip_y, 1e-3 / 8, 1e-3 / 8 * 1e-4);
  EXPECT_NEAR(e.tip_rotation, 1e-3 / 6, 1e-3 / 6 * 1e-4);
  EXPECT_LT(std::abs(e.tip_x - 1.0), 1e-6);
}

// The axis is inextensible: the computed shape keeps unit length at any load.
TEST(FollowerElastica, AxisKeepsItsLengthAtLargeLoad) {
  const auto e = follower_elastica({40.0}, 2000, 0.25, 2001).at(0);
  double len = 0;
  for (std::size_t k = 1; k < e.x.size(); ++k)
    len += std::hypot(e.x[k] - e.x[k - 1], e.y[k] - e.y[k - 1]);
  EXPECT_NEAR(len, 1.0, 1e-6);
}

// Fourth-order Runge-Kutta: halving the step changes the tip by 1/16 as much.
TEST(FollowerElastica, RungeKuttaConvergesAtFourthOrder) {
  const double a = follower_elastica({20.0}, 250).at(0).tip_x,
               b = follower_elastica({20.0}, 500).at(0).tip_x,
               c = follower_elastica({20.0}, 1000).at(0).tip_x;
  EXPECT_NEAR(std::log2((a - b) / (b - c)), 4.0, 0.2);
}

}  // namespace
}  // namespace lsma
