#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "lsma/fem/fe_assembly.hpp"
#include "lsma/run/problem.hpp"
#include "lsma/verify/cantilever_study.hpp"

namespace lsma {
namespace {

const int table1[5][2] = {{20, 2}, {100, 2}, {200, 2}, {200, 4}, {400, 4}};

// Tip deflection from a textbook FE solve: the element-by-element assembled K (not the
// springs), clamped DOFs removed by hand, dense-free sparse LU of Eigen.
double fe_tip_deflection(const CantileverCase& c) {
  const Deck deck = cantilever_deck(c);
  const TriMesh mesh = build_mesh(deck);
  FeModel fe;
  fe.model = c.model;
  fe.plane = PlaneState::stress;
  fe.thickness = deck.thickness;
  fe.region_material = region_materials(deck, mesh);
  const Eigen::SparseMatrix<double> K = assemble_fe_stiffness(mesh, fe);
  const int nd = dofs_per_node(c.model), N = nd * mesh.n_nodes();
  std::vector<int> keep;
  std::vector<char> clamped(mesh.n_nodes(), 0);
  for (int a : mesh.node_groups.at("left")) clamped[a] = 1;
  for (int g = 0; g < N; ++g)
    if (!clamped[g / nd]) keep.push_back(g);
  std::vector<int> index(N, -1);
  for (std::size_t k = 0; k < keep.size(); ++k) index[keep[k]] = static_cast<int>(k);
  std::vector<Eigen::Triplet<double>> trip;
  for (int col = 0; col < K.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it)
      if (index[it.row()] >= 0 && index[it.col()] >= 0)
        trip.emplace_back(index[it.row()], index[it.col()], it.value());
  Eigen::SparseMatrix<double> Kr(keep.size(), keep.size());
  Kr.setFromTriplets(trip.begin(), trip.end());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(keep.size());
  const auto& tip = mesh.node_groups.at("right");
  for (int a : tip) f[index[nd * a + 1]] = CantileverData{}.F / tip.size();
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Kr);
  const Eigen::VectorXd x = lu.solve(f);
  double v = 0;
  for (int a : tip) v += x[index[nd * a + 1]] / tip.size();
  return v;
}

TEST(CantileverStudy, LatticeEqualsIndependentFeSolveOnTheSameMesh) {
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt})
    for (auto d : {DiagonalPattern::alternating, DiagonalPattern::crossed})
      for (const auto& l : {std::array<int, 2>{20, 2}, std::array<int, 2>{200, 4}}) {
        const CantileverCase c{model, l[0], l[1], "points", d};
        const double lattice = run_cantilever(c).tip_deflection;
        // Both solves are backward stable; their forward errors are bounded by cond(K) * eps,
        // about 1e-7 for the slender CST beams. A wrong spring would differ by far more.
        EXPECT_NEAR(lattice, fe_tip_deflection(c), 1e-6 * std::abs(lattice))
            << to_string(model) << " " << l[0] << "x" << l[1] << " " << to_string(d);
      }
}

TEST(CantileverStudy, LsmaBeatsTheCstMappedLatticeAtEveryTableOneSize) {
  for (const char* reading : {"points", "cells"})
    for (const auto& l : table1) {
      const auto lsma =
          run_cantilever({ElementModel::lsma, l[0], l[1], reading, DiagonalPattern::alternating});
      const auto cst =
          run_cantilever({ElementModel::cst, l[0], l[1], reading, DiagonalPattern::alternating});
      EXPECT_LT(lsma.error_percent, cst.error_percent) << l[0] << "x" << l[1] << " " << reading;
    }
}

// Issue 6's targets for OPT against Euler-Bernoulli: at most 1.5 % at every Table 1 lattice
// and 0.3 % at 400 x 4 (cells reading; in the points reading 20 x 2 and 100 x 2 are a single
// layer of triangles through the depth, where OPT overshoots: docs/opt.md).
TEST(CantileverStudy, OptMeetsTheIssueTargetsAtEveryTableOneLattice) {
  for (const auto& l : table1) {
    const auto r =
        run_cantilever({ElementModel::opt, l[0], l[1], "cells", DiagonalPattern::alternating});
    EXPECT_LT(r.error_percent, l[0] == 400 ? 0.3 : 1.5) << l[0] << "x" << l[1];
    if (l[1] == 2) continue;
    const auto p =
        run_cantilever({ElementModel::opt, l[0], l[1], "points", DiagonalPattern::alternating});
    EXPECT_LT(p.error_percent, l[0] == 400 ? 0.3 : 1.5) << l[0] << "x" << l[1] << " points";
  }
}

TEST(CantileverStudy, ErrorFallsWithRefinement) {
  // Table 1 sizes ordered by lattice spacing and depth, then a finer lattice.
  const int seq[6][2] = {{20, 2}, {100, 2}, {200, 2}, {200, 4}, {400, 4}, {800, 8}};
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    double previous = 1e300;
    for (const auto& l : seq) {
      const double err =
          run_cantilever({model, l[0], l[1], "cells", DiagonalPattern::alternating}).error_percent;
      EXPECT_LT(err, previous) << to_string(model) << " " << l[0] << "x" << l[1];
      previous = err;
    }
  }
}

TEST(CantileverStudy, FineLsmaLatticeIsWithinOnePercentOfBeamTheory) {
  const CantileverData beam;
  const auto r =
      run_cantilever({ElementModel::lsma, 800, 8, "cells", DiagonalPattern::alternating});
  EXPECT_LT(std::abs(r.tip_deflection - beam.theory_deflection()) / beam.theory_deflection(), 0.01);
  EXPECT_LT(std::abs(r.tip_rotation_section - beam.theory_rotation()) / beam.theory_rotation(),
            0.01);
}

// The study's scene is the committed deck: §6.1's beam, supports, load and probes as the
// paper gives them (CantileverData), whatever the case overrides.
TEST(CantileverStudy, CommittedDeckHoldsTheBeamOfSectionSixOne) {
  const CantileverData beam;
  const Deck d = cantilever_deck({ElementModel::cst, 20, 2, "cells", DiagonalPattern::crossed});
  EXPECT_EQ(d.model, ElementModel::cst);
  EXPECT_EQ(d.plane, PlaneState::stress);
  EXPECT_EQ(d.thickness, beam.b);
  ASSERT_EQ(d.materials.size(), 1u);
  EXPECT_EQ(d.materials[0].E, beam.E);
  EXPECT_EQ(d.materials[0].nu, beam.nu);
  EXPECT_EQ(d.mesh.rectangle.lx, beam.l);
  EXPECT_EQ(d.mesh.rectangle.ly, beam.h);
  EXPECT_EQ(d.mesh.rectangle.nx, 20);
  EXPECT_EQ(d.mesh.rectangle.ny, 2);
  EXPECT_EQ(d.mesh.rectangle.diagonal, DiagonalPattern::crossed);
  ASSERT_EQ(d.supports.size(), 1u);
  EXPECT_EQ(d.supports[0].set.name, "left");
  for (const auto& v : d.supports[0].value) EXPECT_EQ(v, 0.0);
  ASSERT_EQ(d.loads.size(), 1u);
  EXPECT_EQ(d.loads[0].kind, LoadSpec::Kind::total);
  EXPECT_EQ(d.loads[0].set.name, "right");
  EXPECT_EQ(d.loads[0].fx, 0.0);
  EXPECT_EQ(d.loads[0].fy, beam.F);
  EXPECT_EQ(cantilever_deck({ElementModel::lsma, 20, 2, "points", DiagonalPattern::crossed})
                .mesh.rectangle.nx,
            19);
}

// `lsma run` of the committed deck and the study's row for the deck's own case (lsma,
// 400 x 4 points, alternating) are one pipeline: the same probes to the last bit.
TEST(CantileverStudy, LsmaRunOfTheDeckGivesTheStudyRowBitForBit) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("lsma_cantilever_deck_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const std::string cmd = std::string(LSMA_EXE) + " run --quiet " + LSMA_SOURCE_DIR +
                          "/examples/cantilever/cantilever.toml --out " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  std::filesystem::remove_all(out);
  const auto row =
      run_cantilever({ElementModel::lsma, 400, 4, "points", DiagonalPattern::alternating});
  EXPECT_EQ(j["nodes"].get<int>(), row.nodes);
  EXPECT_EQ(j["springs"].get<int>(), row.springs);
  EXPECT_EQ(j["probes"]["tip_deflection"].get<double>(), row.tip_deflection);
  EXPECT_EQ(j["probes"]["tip_rotation_section"].get<double>(), row.tip_rotation_section);
  EXPECT_EQ(j["probes"]["tip_rotation_phi"].get<double>(), row.tip_rotation_phi);
}

}  // namespace
}  // namespace lsma
