// The deck's nonlinear static analysis ([analysis] type = "nonlinear"): Newton over load
// levels with objective spring forces, dead and follower loads. Checked against the linear
// solve where the loads are small, and against the follower-load elastica (an independent
// beam solution, verify/elastica) on the paper's cantilever, with refinement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "lsma/io/deck.hpp"
#include "lsma/run/probes.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"
#include "lsma/verify/elastica.hpp"

namespace lsma {
namespace {

double probe(const StaticRun& run, const std::string& name) {
  for (const auto& p : run.probes)
    if (p.name == name) return p.value;
  ADD_FAILURE() << "no probe " << name;
  return 0;
}

StaticRun run_deck(const std::string& toml) {
  Problem p = build_problem(parse_deck(toml, "nonlinear.toml"));
  return run_static(p);
}

// A steel cantilever with a tip load: its tip moves 1e-6 of its length, so the nonlinear
// answer is the linear one up to terms of second order in that.
std::string small_load_deck(const std::string& analysis) {
  return "[model]\nelement = \"lsma\"\nthickness = 0.01\n"
         "[[material]]\nE = 210e9\nnu = 0.3\n"
         "[mesh]\nkind = \"rectangle\"\nsize = [0.2, 0.02]\ncells = [20, 2]\n"
         "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
         "[[load]]\nset = \"right\"\nfy = -0.2\nmoment = 1e-4\n"
         "[[probe]]\nname = \"tip_v\"\nset = \"right\"\nquantity = \"v\"\n"
         "[[probe]]\nname = \"tip_rotation\"\nset = \"right\"\nquantity = \"section_rotation\"\n"
         "[analysis]\n" +
         analysis;
}

TEST(NonlinearAnalysis, SmallLoadsGiveTheLinearSolve) {
  const StaticRun linear = run_deck(small_load_deck("type = \"static\"\n"));
  for (const char* forces : {"element", "node_frame"}) {
    // The default ten levels: the first carries a tenth of an already small load, which
    // converges only if the forces' round-off scales with the displacements.
    const StaticRun nonlinear = run_deck(
        small_load_deck("type = \"nonlinear\"\nforces = \"" + std::string(forces) + "\"\n"));
    ASSERT_EQ(nonlinear.levels.size(), 10u);
    EXPECT_DOUBLE_EQ(nonlinear.levels[4].load_factor, 0.5);
    const double v_lin = probe(linear, "tip_v"), r_lin = probe(linear, "tip_rotation");
    ASSERT_LT(std::abs(v_lin), 1e-5);
    EXPECT_NEAR(probe(nonlinear, "tip_v"), v_lin, 1e-5 * std::abs(v_lin)) << forces;
    EXPECT_NEAR(probe(nonlinear, "tip_rotation"), r_lin, 1e-5 * std::abs(r_lin)) << forces;
    // half the load, half the answer
    EXPECT_NEAR(nonlinear.levels[4].probes[0].value, 0.5 * v_lin, 1e-5 * std::abs(v_lin)) << forces;
    for (const auto& level : nonlinear.levels) EXPECT_EQ(level.step_cuts, 0) << forces;
  }
}

// Supports' values are scaled with the loads: a prescribed end displacement of 1e-6 of the
// length reaches a quarter of its value at the first of four levels, and the linear answer
// at the last.
TEST(NonlinearAnalysis, PrescribedValuesAreScaledWithTheLoadFactor) {
  auto deck = [](const std::string& analysis) {
    return "[[material]]\nE = 210e9\nnu = 0.3\n"
           "[mesh]\nkind = \"rectangle\"\nsize = [0.2, 0.02]\ncells = [20, 2]\n"
           "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
           "[[support]]\nset = \"right\"\nv = 2e-7\n"
           "[[probe]]\nname = \"mid_v\"\nset = \"middle\"\nquantity = \"v\"\n"
           "[sets.middle]\nnearest = [0.1, 0.01]\n"
           "[analysis]\n" +
           analysis;
  };
  const double linear = probe(run_deck(deck("type = \"static\"\n")), "mid_v");
  ASSERT_GT(std::abs(linear), 1e-8);
  const StaticRun nonlinear = run_deck(deck("type = \"nonlinear\"\nload_steps = 4\n"));
  EXPECT_NEAR(nonlinear.levels[0].probes[0].value, 0.25 * linear, 1e-5 * std::abs(linear));
  EXPECT_NEAR(probe(nonlinear, "mid_v"), linear, 1e-5 * std::abs(linear));
}

// The paper's follower-load cantilever (§6.2; l = 10 m, h = 0.1 m, b = 1 m, E = 1.2e6 Pa,
// nu = 0, EI = 100 N m^2) at q0 = q l^3 / EI = 10: the tip swings round by 1.56 rad. The
// lattice's tip approaches the elastica's with refinement, at second order.
std::string follower_deck(int nx, int ny) {
  return "[model]\nelement = \"lsma\"\nthickness = 1.0\n"
         "[[material]]\nE = 1.2e6\nnu = 0.0\n"
         "[mesh]\nkind = \"rectangle\"\nsize = [10.0, 0.1]\ncells = [" +
         std::to_string(nx) + ", " + std::to_string(ny) +
         "]\n"
         "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
         "[[load]]\nset = \"top\"\ntype = \"follower\"\nq = 1.0\n"
         "[[probe]]\nname = \"tip_u\"\nset = \"right\"\nquantity = \"u\"\n"
         "[[probe]]\nname = \"tip_v\"\nset = \"right\"\nquantity = \"v\"\n"
         "[[probe]]\nname = \"tip_rotation\"\nset = \"right\"\nquantity = \"section_rotation\"\n"
         "[analysis]\ntype = \"nonlinear\"\nload_steps = 5\n";
}

TEST(NonlinearAnalysis, FollowerLoadedCantileverApproachesTheElastica) {
  const ElasticaPoint ref = follower_elastica({10.0}).front();
  double errors[2], rotation_errors[2];
  int k = 0;
  for (auto [nx, ny] : {std::pair{200, 2}, std::pair{400, 4}}) {
    const StaticRun run = run_deck(follower_deck(nx, ny));
    const double ux = probe(run, "tip_u") / 10.0, uy = probe(run, "tip_v") / 10.0;
    errors[k] = std::max(std::abs(ux - (ref.tip_x - 1.0)), std::abs(uy - ref.tip_y));
    rotation_errors[k] = std::abs(probe(run, "tip_rotation") - ref.tip_rotation);
    std::printf("%d x %d cells: tip error %.3f %% of l, tip rotation %.4f (elastica %.4f)\n", nx,
                ny, 100 * errors[k], probe(run, "tip_rotation"), ref.tip_rotation);
    ++k;
  }
  EXPECT_LT(errors[1], 0.02);
  EXPECT_LT(rotation_errors[1], 0.03);
  EXPECT_LT(errors[1], errors[0] / 3.0) << "second-order convergence expected";
  EXPECT_LT(rotation_errors[1], rotation_errors[0] / 3.0);
}

// At q0 = 40 the end section turns by 3.70 rad, past pi: levels.csv and the probes must
// carry the rotation on continuously (opt is close to the elastica on a coarse lattice).
TEST(NonlinearAnalysis, SectionRotationIsContinuousPastPi) {
  std::string deck = follower_deck(100, 2);
  auto set = [&deck](const std::string& from, const std::string& to) {
    deck.replace(deck.find(from), from.size(), to);
  };
  set("element = \"lsma\"", "element = \"opt\"");
  set("q = 1.0", "q = 4.0");
  set("load_steps = 5", "load_steps = 20");
  const StaticRun run = run_deck(deck);
  const double ref = follower_elastica({40.0}).front().tip_rotation;
  ASSERT_GT(ref, M_PI);
  EXPECT_NEAR(probe(run, "tip_rotation"), ref, 0.05);
  for (std::size_t k = 1; k < run.levels.size(); ++k)
    EXPECT_GT(run.levels[k].probes[2].value, run.levels[k - 1].probes[2].value) << "level " << k;
}

TEST(NonlinearAnalysis, FiniteSectionRotationIsTheRigidRotationAtAnyAngle) {
  TriMesh mesh;
  mesh.x = {1.0, 1.0, 1.0};
  mesh.y = {0.0, 0.5, 1.0};
  const std::vector<int> nodes = {0, 1, 2};
  for (double theta : {0.3, 2.0, 3.5}) {
    double u[3], v[3];
    for (int a = 0; a < 3; ++a) {  // rigid rotation about (0.2, 0.1) and a translation
      const double X = mesh.x[a] - 0.2, Y = mesh.y[a] - 0.1;
      u[a] = std::cos(theta) * X - std::sin(theta) * Y + 0.2 + 0.7 - mesh.x[a];
      v[a] = std::sin(theta) * X + std::cos(theta) * Y + 0.1 - 0.4 - mesh.y[a];
    }
    EXPECT_NEAR(finite_section_rotation(nodes, mesh, u, v), std::remainder(theta, 2 * M_PI), 1e-12)
        << theta;
  }
}

}  // namespace
}  // namespace lsma
