// The example decks are documentation; here they are also tests: each runs through the
// program, and the cantilever example gives the study's answer for the same lattice.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lsma/verify/cantilever_study.hpp"

namespace lsma {
namespace {

nlohmann::json run_example(const std::string& deck, const std::string& name) {
  const auto out = std::filesystem::temp_directory_path() / ("lsma_example_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(LSMA_EXE) + " run --quiet " + LSMA_SOURCE_DIR "/examples/" + deck + " --out " + out.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  EXPECT_TRUE(in.good());
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(std::filesystem::exists(out / "lattice.vtu"));
  std::filesystem::remove_all(out);
  return j;
}

TEST(Examples, CantileverDeckGivesTheStudyAnswer) {
  const auto j = run_example("cantilever/cantilever.toml", "cantilever");
  const auto row = run_cantilever({ElementModel::lsma, 400, 4, "points", DiagonalPattern::alternating});
  EXPECT_EQ(j["nodes"], row.nodes);
  EXPECT_DOUBLE_EQ(j["probes"]["tip_deflection"].get<double>(), row.tip_deflection);
  EXPECT_DOUBLE_EQ(j["probes"]["tip_rotation_section"].get<double>(), row.tip_rotation_section);
}

// Plate with a hole in tension: under the same traction a body with material removed is
// more compliant (complementary energy), so the end displacement exceeds sigma L / E of the
// intact plate; the hole (r/H = 1/4) softens it by well under a factor 2.
TEST(Examples, PlateWithHoleIsSofterThanTheIntactPlate) {
  const auto j = run_example("plate_hole/plate_hole.toml", "plate_hole");
  const double sigma = 1e6, E = 70e9, L = 2.0;
  const double u = j["probes"]["right_u_mean"].get<double>();
  EXPECT_GT(u, sigma * L / E);
  EXPECT_LT(u, 2 * sigma * L / E);
}

}  // namespace
}  // namespace lsma
