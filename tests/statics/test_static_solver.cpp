#include <gtest/gtest.h>

#include <cmath>

#include "../mapping/mapping_test_util.hpp"
#include "lsma/core/error.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {
namespace {

const double E = 36e9, nu = 0.18;

FeModel one_material(ElementModel m) {
  FeModel fe = test::fe_model(m, PlaneState::stress);
  fe.region_material = {Material{"c", E, nu, 2400}};
  return fe;
}

TriMesh bar(DiagonalPattern d) {
  RectangleSpec s;
  s.lx = 1.0;
  s.ly = 0.2;
  s.nx = 10;
  s.ny = 4;
  s.diagonal = d;
  return rectangle_mesh(s);
}

// Uniaxial tension sigma on both ends, statically determinate supports: u = sigma x / E,
// v = -nu sigma y / E, phi = 0 (plane stress). Exact for both elements only if the edge
// traction is distributed consistently: for Allman that includes the corner moments of the
// quadratic normal displacement (without them phi at the corners is not in equilibrium).
TEST(StaticSolver, UniaxialTensionIsExactForEveryModelAndEveryDiagonal) {
  const double sigma = 2e6;
  for (auto d : {DiagonalPattern::one_way, DiagonalPattern::alternating, DiagonalPattern::crossed})
    for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
      const TriMesh m = bar(d);
      const FeModel fe = one_material(model);
      const Lattice lat = map_fe_to_springs(m, fe).lattice;
      BoundaryConditions bc(m.n_nodes());
      const int top_left = m.node_groups.at("left").back();
      add_support(bc, {0, top_left}, 0, 0.0);
      add_support(bc, {0}, 1, 0.0);
      add_support(bc, {0}, 2, 0.0);
      ASSERT_EQ(add_edge_traction(bc, m, lat, m.node_groups.at("right"), sigma, 0.0, fe.thickness),
                4);
      ASSERT_EQ(add_edge_traction(bc, m, lat, m.node_groups.at("left"), -sigma, 0.0, fe.thickness),
                4);
      const StaticSolution sol = solve_static(lat, bc);
      const double scale = sigma / E;
      for (int a = 0; a < m.n_nodes(); ++a) {
        EXPECT_NEAR(sol.u[a], sigma * m.x[a] / E, 1e-10 * scale);
        EXPECT_NEAR(sol.v[a], -nu * sigma * m.y[a] / E, 1e-10 * scale);
        EXPECT_NEAR(sol.phi[a], 0.0, 1e-10 * scale);
      }
      EXPECT_LT(sol.relative_residual, 1e-10);
    }
}

// Pure shear tau on all four sides: u = gamma y / 2, v = gamma x / 2, phi = 0, gamma = tau/G.
// The second support prescribes the exact non-zero v at (L, 0).
TEST(StaticSolver, PureShearWithPrescribedDisplacementIsExact) {
  const double tau = 1e6, G = E / (2 * (1 + nu)), gamma = tau / G;
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    const TriMesh m = bar(DiagonalPattern::alternating);
    const FeModel fe = one_material(model);
    const Lattice lat = map_fe_to_springs(m, fe).lattice;
    BoundaryConditions bc(m.n_nodes());
    add_support(bc, {0}, 0, 0.0);
    add_support(bc, {0}, 1, 0.0);
    add_support(bc, {0}, 2, 0.0);
    add_support(bc, {10}, 1, gamma * 1.0 / 2);  // node (10, 0) is (L, 0)
    add_edge_traction(bc, m, lat, m.node_groups.at("right"), 0.0, tau, fe.thickness);
    add_edge_traction(bc, m, lat, m.node_groups.at("left"), 0.0, -tau, fe.thickness);
    add_edge_traction(bc, m, lat, m.node_groups.at("top"), tau, 0.0, fe.thickness);
    add_edge_traction(bc, m, lat, m.node_groups.at("bottom"), -tau, 0.0, fe.thickness);
    const StaticSolution sol = solve_static(lat, bc);
    for (int a = 0; a < m.n_nodes(); ++a) {
      EXPECT_NEAR(sol.u[a], gamma * m.y[a] / 2, 1e-9 * gamma);
      EXPECT_NEAR(sol.v[a], gamma * m.x[a] / 2, 1e-9 * gamma);
      EXPECT_NEAR(sol.phi[a], 0.0, 1e-9 * gamma);
    }
  }
}

TEST(StaticSolver, UnsupportedPhiNamesAllmansEqualRotationMode) {
  const TriMesh m = bar(DiagonalPattern::alternating);
  const Lattice lat = map_fe_to_springs(m, one_material(ElementModel::lsma)).lattice;
  BoundaryConditions bc(m.n_nodes());
  add_support(bc, m.node_groups.at("left"), 0, 0.0);
  add_support(bc, m.node_groups.at("left"), 1, 0.0);
  add_total_load(bc, m.node_groups.at("right"), 0.0, 1.0, 0.0);
  try {
    solve_static(lat, bc);
    FAIL() << "expected a SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("equal-rotation"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("phi"), std::string::npos) << e.what();
  }
  // The same supports are enough for the cst model, which has no phi, and for opt, whose
  // uniform-phi mode carries energy.
  const Lattice cst = map_fe_to_springs(m, one_material(ElementModel::cst)).lattice;
  EXPECT_NO_THROW(solve_static(cst, bc));
  const Lattice opt = map_fe_to_springs(m, one_material(ElementModel::opt)).lattice;
  EXPECT_NO_THROW(solve_static(opt, bc));
}

TEST(StaticSolver, MissingSupportsNameTheFreeRigidMotion) {
  const TriMesh m = bar(DiagonalPattern::one_way);
  const Lattice lat = map_fe_to_springs(m, one_material(ElementModel::cst)).lattice;
  BoundaryConditions bc(m.n_nodes());
  add_support(bc, m.node_groups.at("bottom"), 1, 0.0);  // v held: x-translation still free
  try {
    solve_static(lat, bc);
    FAIL() << "expected a SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("translation in x"), std::string::npos) << e.what();
  }
}

// For opt this holds only with the node-frame terms in the diagonal blocks (lattice.hpp).
TEST(StaticSolver, LatticeStiffnessEqualsFeStiffness) {
  const TriMesh m = test::distorted_two_material_mesh(4);
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    const FeModel fe = test::fe_model(model);
    const Eigen::SparseMatrix<double> Kfe = assemble_fe_stiffness(m, fe);
    const Eigen::SparseMatrix<double> Klat =
        assemble_lattice_stiffness(map_fe_to_springs(m, fe).lattice);
    EXPECT_LT(Eigen::MatrixXd(Kfe - Klat).norm(), 1e-12 * Eigen::MatrixXd(Kfe).norm());
  }
}

}  // namespace
}  // namespace lsma
