#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "lsma/verify/follower_study.hpp"

namespace lsma {
namespace {

// The follower-load cantilever on coarse lattices (the study itself uses 800 x 8 cells): the
// error against the elastica falls with refinement, and the end section turns as the
// elastica's does. Assertions against the elastica solved independently, not stored numbers.
TEST(FollowerStudy, LatticeApproachesTheElasticaWithRefinement) {
  FollowerCase coarse{200, 2, DiagonalPattern::alternating, 2, 8.0};
  FollowerCase fine{400, 4, DiagonalPattern::alternating, 2, 8.0};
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
  FollowerCase coarse{200, 2, DiagonalPattern::alternating, 2, 8.0, ElementModel::opt};
  const auto a = run_follower(coarse);
  ASSERT_EQ(a.rows.size(), 2u);
  for (const auto& r : a.rows) {
    EXPECT_LT(r.error_percent_of_l, 1.0) << "q0 = " << r.q0;
    EXPECT_NEAR(r.tip_rotation, r.ref_tip_rotation, 0.01 * r.ref_tip_rotation);
    EXPECT_NEAR(r.tip_phi, r.tip_rotation, 0.01 * r.tip_rotation);
  }
}

// The study's scene is the committed deck: §6.2's beam (l = 10 m, h = 0.1 m, b = 1 m,
// E = 1.2 MPa, nu = 0), clamped on the left, the follower load on the top face, with
// q l^3 / EI = q0_max after the case's overrides.
TEST(FollowerStudy, CommittedDeckHoldsTheBeamOfSectionSixTwo) {
  const Deck d = follower_deck({200, 2, DiagonalPattern::crossed, 4, 8.0, ElementModel::opt});
  const double l = 10, h = 0.1, b = 1, E = 1.2e6, EI = E * b * h * h * h / 12;
  EXPECT_EQ(d.model, ElementModel::opt);
  EXPECT_EQ(d.plane, PlaneState::stress);
  EXPECT_EQ(d.thickness, b);
  ASSERT_EQ(d.materials.size(), 1u);
  EXPECT_EQ(d.materials[0].E, E);
  EXPECT_EQ(d.materials[0].nu, 0.0);
  EXPECT_EQ(d.mesh.rectangle.lx, l);
  EXPECT_EQ(d.mesh.rectangle.ly, h);
  EXPECT_EQ(d.mesh.rectangle.nx, 200);
  EXPECT_EQ(d.mesh.rectangle.ny, 2);
  EXPECT_EQ(d.mesh.rectangle.diagonal, DiagonalPattern::crossed);
  EXPECT_EQ(d.analysis.kind, AnalysisSpec::Kind::nonlinear);
  EXPECT_EQ(d.analysis.nonlinear.load_steps, 4);
  EXPECT_EQ(d.analysis.nonlinear.forces, AnalysisSpec::Forces::element);
  ASSERT_EQ(d.supports.size(), 1u);
  EXPECT_EQ(d.supports[0].set.name, "left");
  for (const auto& v : d.supports[0].value) EXPECT_EQ(v, 0.0);
  ASSERT_EQ(d.loads.size(), 1u);
  EXPECT_EQ(d.loads[0].kind, LoadSpec::Kind::follower);
  EXPECT_EQ(d.loads[0].set.name, "top");
  EXPECT_NEAR(d.loads[0].q * l * l * l / EI, 8.0, 1e-13);
}

// `lsma run` of the committed deck, changed in its text to a coarse case (cells, load steps,
// q), and the study's rows for that case are one pipeline: the last level's probes and
// Newton count to the last bit.
TEST(FollowerStudy, LsmaRunOfTheDeckGivesTheStudyRowBitForBit) {
  const FollowerCase c{200, 2, DiagonalPattern::alternating, 2, 8.0};
  std::ifstream committed(std::string(LSMA_SOURCE_DIR) +
                          "/examples/follower_cantilever/follower_cantilever.toml");
  ASSERT_TRUE(committed.good());
  std::stringstream text;
  text << committed.rdbuf();
  std::string deck = text.str();
  char q[64];
  std::snprintf(q, sizeof q, "q = %.17g", follower_deck(c).loads[0].q);
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"cells", "cells = [200, 2]"},
                                   {"load_steps", "load_steps = 2"},
                                   {"q", q}}) {
    const std::regex line("(^|\n)" + key + " = (\\[[^\\]\n]*\\]|[^ \n#]+)( |\n)");
    ASSERT_EQ(
        std::distance(std::sregex_iterator(deck.begin(), deck.end(), line), std::sregex_iterator()),
        1)
        << key;
    deck = std::regex_replace(deck, line, "$1" + value + "$3");
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("lsma_follower_deck_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "follower.toml") << deck;
  const std::string cmd = std::string(LSMA_EXE) + " run --quiet " +
                          (dir / "follower.toml").string() + " --out " + (dir / "out").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << deck;
  std::ifstream in(dir / "out" / "summary.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  std::filesystem::remove_all(dir);

  const FollowerResult study = run_follower(c);
  ASSERT_EQ(study.rows.size(), 2u);
  const FollowerRow& r = study.rows[1];
  EXPECT_EQ(r.q0, 8.0);
  EXPECT_EQ(j["nodes"].get<int>(), study.nodes);
  EXPECT_EQ(j["probes"]["tip_u"].get<double>() / 10.0, r.ux_over_l);
  EXPECT_EQ(j["probes"]["tip_v"].get<double>() / 10.0, r.uy_over_l);
  EXPECT_EQ(j["probes"]["tip_rotation"].get<double>(), r.tip_rotation);
  EXPECT_EQ(j["probes"]["tip_phi"].get<double>(), r.tip_phi);
  EXPECT_EQ(j["solver"]["levels"][1]["newton_iterations"].get<int>(), r.newton_iterations);
  EXPECT_EQ(j["solver"]["levels"][1]["relative_residual"].get<double>(), r.newton_residual);
}

}  // namespace
}  // namespace lsma
