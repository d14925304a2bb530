// Reaction and internal-force probes (run/probes.hpp), checked against statics and the energy
// ledger rather than earlier runs: a clamped cantilever's reactions balance its tip load, and
// the internal force on its right part balances the load on that part (free-body
// equilibrium); a large deflection moves the moment arm of the load by the tip's u; in a
// dynamic run the work of the reactions of a pulled end, integrated from timeseries.csv
// (trapezoid, every step), is the ledger's external work.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lsma/io/deck.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/run/static_run.hpp"

namespace lsma {
namespace {

std::map<std::string, double> probes_of(const std::vector<ProbeValue>& values) {
  std::map<std::string, double> m;
  for (const auto& p : values) m[p.name] = p.value;
  return m;
}

// A steel cantilever 0.2 x 0.02 m, clamped at x = 0, a total tip force fy = P on its right
// end; the probes read the clamp's reactions and the internal force on the part x > 0.1.
constexpr double L = 0.2, P = -150.0;

std::string cantilever_deck(const std::string& element, const std::string& analysis, double load) {
  return "[model]\nelement = \"" + element +
         "\"\nthickness = 0.01\n"
         "[[material]]\nE = 210e9\nnu = 0.3\n"
         "[mesh]\nkind = \"rectangle\"\nsize = [0.2, 0.02]\ncells = [20, 4]\n"
         "[sets.right_part]\nbox = [0.105, -1.0, 1.0, 1.0]\n"
         "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
         "[[load]]\nset = \"right\"\nfy = " +
         std::to_string(load) +
         "\n"
         "[[probe]]\nname = \"clamp_x\"\nset = \"left\"\nquantity = \"reaction_x\"\n"
         "[[probe]]\nname = \"clamp_y\"\nset = \"left\"\nquantity = \"reaction_y\"\n"
         "[[probe]]\nname = \"clamp_m\"\nset = \"left\"\nquantity = \"reaction_moment\"\n"
         "[[probe]]\nname = \"clamp_m_off\"\nset = \"left\"\nquantity = \"reaction_moment\"\n"
         "about = [0.05, 0.0]\n"
         "[[probe]]\nname = \"tip_y\"\nset = \"right\"\nquantity = \"reaction_y\"\n"
         "[[probe]]\nname = \"part_x\"\nset = \"right_part\"\nquantity = \"internal_x\"\n"
         "[[probe]]\nname = \"part_y\"\nset = \"right_part\"\nquantity = \"internal_y\"\n"
         "[[probe]]\nname = \"part_m\"\nset = \"right_part\"\nquantity = \"internal_moment\"\n"
         "about = [0.1, 0.01]\n"
         "[[probe]]\nname = \"tip_u\"\nset = \"right\"\nquantity = \"u\"\n"
         "[analysis]\n" +
         analysis;
}

// Linear statics: f_int + f_ext + R = 0 at every DOF, so the reactions carry the load
// (force and moment about any point, the load's arm from the clamp being L - c_x), and the
// internal force on the right part is minus the load on it. The tip carries no support.
TEST(ForceProbes, StaticCantileverReactionsBalanceTheTipLoad) {
  for (const char* element : {"lsma", "cst", "opt"}) {
    SCOPED_TRACE(element);
    Problem p =
        build_problem(parse_deck(cantilever_deck(element, "type = \"static\"\n", P), "c.toml"));
    auto m = probes_of(run_static(p).probes);
    const double tol = 1e-10 * std::abs(P), mtol = 1e-10 * std::abs(P) * L;
    EXPECT_NEAR(m["clamp_y"], -P, tol);
    EXPECT_NEAR(m["clamp_x"], 0.0, tol);
    EXPECT_NEAR(m["clamp_m"], -P * L, mtol);  // about the clamp's centroid (0, 0.01)
    EXPECT_NEAR(m["clamp_m_off"], -P * (L - 0.05), mtol);
    EXPECT_EQ(m["tip_y"], 0.0);  // free DOFs contribute nothing
    EXPECT_NEAR(m["part_y"], -P, tol);
    EXPECT_NEAR(m["part_x"], 0.0, tol);
    EXPECT_NEAR(m["part_m"], -P * (L - 0.1), mtol);
  }
}

// The same scene turned a quarter turn ([mesh] rotate = 90 about the origin): the load fy = P
// becomes fx = -P, so the clamp's reaction in the global axes is (P, 0); moments do not change,
// and the deck's `about` point turns with the scene.
TEST(ForceProbes, TurnedSceneTurnsTheReactionsAndKeepsTheMoments) {
  std::string deck = cantilever_deck("lsma", "type = \"static\"\n", P);
  const std::string cells = "cells = [20, 4]\n";
  deck.insert(deck.find(cells) + cells.size(), "rotate = 90\n");
  Problem p = build_problem(parse_deck(deck, "c.toml"));
  auto m = probes_of(run_static(p).probes);
  const double tol = 1e-10 * std::abs(P), mtol = 1e-10 * std::abs(P) * L;
  EXPECT_NEAR(m["clamp_x"], P, tol);
  EXPECT_NEAR(m["clamp_y"], 0.0, tol);
  EXPECT_NEAR(m["clamp_m"], -P * L, mtol);
  EXPECT_NEAR(m["clamp_m_off"], -P * (L - 0.05), mtol);
  EXPECT_NEAR(m["part_m"], -P * (L - 0.1), mtol);
}

// Dynamic relaxation reaches the same equilibrium to its tolerance (1e-10 of the load; a
// stubby 0.2 x 0.1 m beam, which relaxes in a few thousand iterations).
TEST(ForceProbes, RelaxedCantileverReactionsBalanceTheTipLoad) {
  std::string deck = cantilever_deck("lsma", "type = \"relaxation\"\n", P);
  const std::string slender = "size = [0.2, 0.02]\ncells = [20, 4]";
  deck.replace(deck.find(slender), slender.size(), "size = [0.2, 0.1]\ncells = [8, 4]");
  Problem p = build_problem(parse_deck(deck, "c.toml"));
  auto m = probes_of(run_static(p).probes);
  EXPECT_NEAR(m["clamp_y"], -P, 1e-8 * std::abs(P));
  EXPECT_NEAR(m["clamp_m"], -P * L, 1e-8 * std::abs(P) * L);
  EXPECT_NEAR(m["part_y"], -P, 1e-8 * std::abs(P));
  EXPECT_NEAR(m["part_m"], -P * (L - 0.1), 1e-8 * std::abs(P) * L);
}

// A large tip load (deflection about a fifth of the length): the dead load's moment about the
// clamp is P times its current arm L + u_tip (u_tip < 0: the tip has moved in by about 2 % of
// L). The co-rotated triangles' forces balance each triangle's force exactly and its moment to
// second order in the strain (each K_e annihilates the rigid rotation of the turned reference
// corners, not of the current ones), so the clamp's moment is -P (L + u_tip) to about 1e-5 of
// P L at strains of 3 %, and 2 % away from the reference-arm value -P L. Every level is checked
// (levels.csv holds the same values).
TEST(ForceProbes, LargeDeflectionMomentArmIsTheCurrentOne) {
  const double big = -21000.0;
  Problem p = build_problem(
      parse_deck(cantilever_deck("lsma", "type = \"nonlinear\"\nload_steps = 5\n", big), "c.toml"));
  const StaticRun run = run_static(p);
  ASSERT_EQ(run.levels.size(), 5u);
  for (const LoadLevel& level : run.levels) {
    auto m = probes_of(level.probes);
    const double load = level.load_factor * big;
    EXPECT_NEAR(m["clamp_y"], -load, 1e-8 * std::abs(load));
    EXPECT_NEAR(m["part_y"], -load, 1e-8 * std::abs(load));
    EXPECT_NEAR(m["clamp_m"], -load * (L + m["tip_u"]), 1e-4 * std::abs(load) * L);
  }
  auto m = probes_of(run.probes);
  ASSERT_LT(m["tip_u"], -0.01 * L);  // the arm moved well beyond the tolerance
}

std::vector<std::map<std::string, double>> read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string s; std::getline(hs, s, ',');) names.push_back(s);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, double> row;
    std::string s;
    for (std::size_t k = 0; std::getline(ls, s, ','); ++k) row[names.at(k)] = std::stod(s);
    rows.push_back(row);
  }
  return rows;
}

// The work of the reactions on the driven end, integral of R . v dt with v the velocity the
// deck prescribes (V t / t_r during the ramp, V after), trapezoid over the rows of every step.
double reaction_work(const std::vector<std::map<std::string, double>>& rows,
                     const std::string& probe, double V, double t_ramp) {
  auto v = [&](double t) { return V * std::min(1.0, t / t_ramp); };
  double w = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double t0 = rows[k - 1].at("time"), t1 = rows[k].at("time");
    w += 0.5 * (rows[k - 1].at(probe) * v(t0) + rows[k].at(probe) * v(t1)) * (t1 - t0);
  }
  return w;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 ("lsma_force_probes_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

// An aluminium plate pulled at its right end (u at 1 m/s, ramped over 20 us), held in u at
// its left end: only the pulled end's reactions work, and their work is the ledger's.
TEST(ForceProbes, DynamicReactionWorkIsTheExternalWork) {
  for (const char* element : {"lsma", "cst", "opt"}) {
    SCOPED_TRACE(element);
    const std::string deck =
        "[model]\nelement = \"" + std::string(element) +
        "\"\nthickness = 0.01\n"
        "[[material]]\nE = 70e9\nnu = 0.3\ndensity = 2700\n"
        "[mesh]\nkind = \"rectangle\"\nsize = [0.1, 0.05]\ncells = [10, 5]\n"
        "[sets.corner]\nnearest = [0.0, 0.0]\n"
        "[[support]]\nset = \"left\"\nfix = [\"u\"]\n"
        "[[support]]\nset = \"corner\"\nfix = [\"v\"]\n"
        "[[motion]]\nset = \"right\"\ndof = \"u\"\nvalue = 1.0\n"
        "time = { kind = \"ramp\", t0 = 0.0, t1 = 2e-5 }\n"
        "[[probe]]\nname = \"pull\"\nset = \"right\"\nquantity = \"reaction_x\"\n"
        "[[probe]]\nname = \"pull_y\"\nset = \"right\"\nquantity = \"reaction_y\"\n"
        "[[probe]]\nname = \"held\"\nset = \"left\"\nquantity = \"reaction_x\"\n"
        "[analysis]\ntype = \"dynamic\"\nend_time = 1e-4\n"
        "[output]\ncsv_interval = 1\nvtu = false\n";
    Problem p = build_problem(parse_deck(deck, "pull.toml"));
    const auto dir = temp_dir(element);
    const DynamicRunResult r = run_dynamic(p, dir.string(), {});
    const auto rows = read_csv(dir / "timeseries.csv");
    std::filesystem::remove_all(dir);
    ASSERT_EQ(static_cast<long>(rows.size()), r.steps + 1);
    const double W = r.energy.external_work;
    ASSERT_GT(W, 0.0);
    EXPECT_NEAR(reaction_work(rows, "pull", 1.0, 2e-5), W, 0.005 * W);
    for (const auto& row : rows) EXPECT_EQ(row.at("pull_y"), 0.0);  // v of the end is free
    // The held end pulls back once the wave has reached it (the plate is 0.1 m long, the
    // longitudinal wave takes about 19 us).
    EXPECT_LT(rows.back().at("held"), 0.0);
  }
}

// The same with fracture: the strip example (node-frame forces, breaks, contact), every
// step a row; the reactions after each break carry the forces after it.
TEST(ForceProbes, FractureRunReactionWorkIsTheExternalWork) {
  Deck d = read_deck(LSMA_SOURCE_DIR "/examples/pulled_strip/strip.toml");
  d.output.csv_interval = 1;
  d.output.vtu = false;
  Problem p = build_problem(d);
  const auto dir = temp_dir("strip");
  const DynamicRunResult r = run_dynamic(p, dir.string(), {});
  const auto rows = read_csv(dir / "timeseries.csv");
  std::filesystem::remove_all(dir);
  ASSERT_GT(r.breaks.size(), 10u);
  const double W = r.energy.external_work;
  EXPECT_NEAR(reaction_work(rows, "pull_force", 0.01, 20e-6), W, 0.005 * W);
}

}  // namespace
}  // namespace lsma
