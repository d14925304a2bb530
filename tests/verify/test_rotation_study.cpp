#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "lsma/verify/rotation_study.hpp"

namespace lsma {
namespace {

// The study's table says what the paper's Fig. 1 says, in numbers: Born's spurious force
// grows like theta, the global-difference LSMA springs' like theta^2 (intact) and like theta
// once springs are broken, the node-frame forces stay at round-off.
TEST(RotationStudy, BornIsLinearInThetaGlobalLsmaQuadraticNodeFrameZero) {
  const auto j = nlohmann::json::parse(rotation_study().json);
  const auto& intact = j["intact"];
  const auto& broken = j["broken"];
  ASSERT_GE(intact.size(), 3u);
  // rows 0 and 1: 0.01 and 0.1 degrees
  EXPECT_NEAR(intact[1]["born"].get<double>() / intact[0]["born"].get<double>(), 10.0, 0.1);
  EXPECT_NEAR(intact[1]["lsma_global"].get<double>() / intact[0]["lsma_global"].get<double>(),
              100.0, 1.0);
  EXPECT_NEAR(broken[1]["lsma_global"].get<double>() / broken[0]["lsma_global"].get<double>(), 10.0,
              0.1);
  // OPT's linear springs are the linearized node-frame form: quadratic, intact or broken.
  for (const auto* rows : {&intact, &broken})
    EXPECT_NEAR((*rows)[1]["opt_linear"].get<double>() / (*rows)[0]["opt_linear"].get<double>(),
                100.0, 1.0);
  for (const auto* rows : {&intact, &broken})
    for (const auto& r : *rows) {
      EXPECT_LT(r["node_frame_phi"].get<double>(), 1e-12);
      EXPECT_LT(r["node_frame_chords"].get<double>(), 1e-12);
      EXPECT_LT(r["opt_node_frame_chords"].get<double>(), 1e-12);
      EXPECT_GT(r["born"].get<double>(), 1e-5);
    }
}

}  // namespace
}  // namespace lsma
