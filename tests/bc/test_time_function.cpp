#include <gtest/gtest.h>

#include "lsma/bc/time_function.hpp"

namespace lsma {
namespace {

TEST(TimeFunction, RampRisesLinearlyAndIntegratesToItsArea) {
  const auto f = TimeFunction::ramp(1.0, 3.0);
  EXPECT_DOUBLE_EQ(f(0.5), 0.0);
  EXPECT_DOUBLE_EQ(f(2.0), 0.5);
  EXPECT_DOUBLE_EQ(f(5.0), 1.0);
  EXPECT_NEAR(f.integral(2.0), 0.25, 1e-15);       // triangle 1 x 0.5 / 2
  EXPECT_NEAR(f.integral(5.0), 1.0 + 2.0, 1e-15);  // ramp area 1 + 2 s at full value
}

TEST(TimeFunction, StepAndConstant) {
  const auto s = TimeFunction::step(0.2);
  EXPECT_DOUBLE_EQ(s(0.1), 0.0);
  EXPECT_DOUBLE_EQ(s(0.2), 1.0);
  EXPECT_NEAR(s.integral(1.0), 0.8, 1e-15);
  EXPECT_NEAR(TimeFunction::constant_one().integral(2.5), 2.5, 1e-15);
}

TEST(TimeFunction, TableInterpolatesAndIntegratesExactly) {
  const auto f = TimeFunction::table({0.0, 1.0, 2.0}, {0.0, 2.0, -2.0});
  EXPECT_DOUBLE_EQ(f(0.5), 1.0);
  EXPECT_DOUBLE_EQ(f(1.5), 0.0);
  EXPECT_DOUBLE_EQ(f(3.0), -2.0);  // held after the last point
  EXPECT_NEAR(f.integral(1.0), 1.0, 1e-15);
  EXPECT_NEAR(f.integral(2.0), 1.0 + 0.0, 1e-15);
  EXPECT_NEAR(f.integral(3.0), -2.0 + 1.0, 1e-15);
}

}  // namespace
}  // namespace lsma
