#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "../mapping/mapping_test_util.hpp"
#include "../support/scenes.hpp"
#include "lsma/core/error.hpp"
#include "lsma/mapping/spring_mapping.hpp"
#include "lsma/mesh/gmsh_reader.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {
namespace {

const double E = 36e9, nu = 0.18;

// A 1 m x 0.2 m bar of 10 x 4 cells, one concrete-like material, plane stress, thickness 0.02 m.
Problem bar(ElementModel model, DiagonalPattern d) {
  return test::plate({.model = model,
                      .plane = PlaneState::stress,
                      .thickness = 0.02,
                      .material = {"c", E, nu, 2400, 0},
                      .lx = 1.0,
                      .ly = 0.2,
                      .nx = 10,
                      .ny = 4,
                      .diagonal = d});
}

// Every DOF prescribed (a rigid rotation here): nothing is left to solve, and the answer is
// the prescribed field itself, whatever the loads (for cst, phi is no DOF and stays 0).
TEST(StaticSolver, EverythingPrescribedGivesThePrescribedField) {
  const double theta = 1e-3;
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    const Problem p = bar(model, DiagonalPattern::alternating);
    const TriMesh& m = p.mesh;
    const Lattice& lat = p.lattice;
    BoundaryConditions bc(m.n_nodes());
    for (int a = 0; a < m.n_nodes(); ++a) {
      add_support(bc, {a}, 0, -theta * m.y[a]);
      add_support(bc, {a}, 1, theta * m.x[a]);
      add_support(bc, {a}, 2, theta);
      bc.fx[a] = 1.0;  // a load on prescribed DOFs only changes the reactions
    }
    const StaticSolution sol = solve_static(lat, bc);
    ASSERT_EQ(sol.n_free, 0);
    for (int a = 0; a < m.n_nodes(); ++a) {
      EXPECT_EQ(sol.u[a], -theta * m.y[a]);
      EXPECT_EQ(sol.v[a], theta * m.x[a]);
      EXPECT_EQ(sol.phi[a], lat.has_rotation() ? theta : 0.0);
    }
  }
}

// Uniaxial tension sigma on both ends, statically determinate supports: u = sigma x / E,
// v = -nu sigma y / E, phi = 0 (plane stress). Exact for both elements only if the edge
// traction is distributed consistently: for Allman that includes the corner moments of the
// quadratic normal displacement (without them phi at the corners is not in equilibrium).
TEST(StaticSolver, UniaxialTensionIsExactForEveryModelAndEveryDiagonal) {
  const double sigma = 2e6;
  for (auto d : {DiagonalPattern::one_way, DiagonalPattern::alternating, DiagonalPattern::crossed})
    for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
      const Problem p = bar(model, d);
      const TriMesh& m = p.mesh;
      const FeModel& fe = p.fe;
      const Lattice& lat = p.lattice;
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
      EXPECT_LE(sol.relative_residual, 1e-12);
    }
}

// Pure shear tau on all four sides: u = gamma y / 2, v = gamma x / 2, phi = 0, gamma = tau/G.
// The second support prescribes the exact non-zero v at (L, 0).
TEST(StaticSolver, PureShearWithPrescribedDisplacementIsExact) {
  const double tau = 1e6, G = E / (2 * (1 + nu)), gamma = tau / G;
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    const Problem p = bar(model, DiagonalPattern::alternating);
    const TriMesh& m = p.mesh;
    const FeModel& fe = p.fe;
    const Lattice& lat = p.lattice;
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
    EXPECT_LE(sol.relative_residual, 1e-12);  // the prescribed v enters the residual too
  }
}

TEST(StaticSolver, UnsupportedPhiNamesAllmansEqualRotationMode) {
  const Problem p = bar(ElementModel::lsma, DiagonalPattern::alternating);
  const TriMesh& m = p.mesh;
  const Lattice& lat = p.lattice;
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
  const Lattice cst = bar(ElementModel::cst, DiagonalPattern::alternating).lattice;
  EXPECT_NO_THROW(solve_static(cst, bc));
  const Lattice opt = bar(ElementModel::opt, DiagonalPattern::alternating).lattice;
  EXPECT_NO_THROW(solve_static(opt, bc));
}

TEST(StaticSolver, MissingSupportsNameTheFreeRigidMotion) {
  const Problem p = bar(ElementModel::cst, DiagonalPattern::one_way);
  const TriMesh& m = p.mesh;
  const Lattice& lat = p.lattice;
  BoundaryConditions bc(m.n_nodes());
  add_support(bc, m.node_groups.at("bottom"), 1, 0.0);  // v held: x-translation still free
  try {
    solve_static(lat, bc);
    FAIL() << "expected a SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("translation in x"), std::string::npos) << e.what();
  }
}

// For opt this holds only with the node-frame terms in the diagonal blocks
// (forces/stiffness_entries.hpp).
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

// The cantilever of the paper's §6.1 (l = 1 m, h = b = 0.01 m, E = 200 GPa, nu = 0.22) on
// the unstructured Gmsh mesh of 2442 points (tests/data/cantilever_gmsh.geo): clamped in u,
// v, phi at x = 0, F = 10 N in y split over the nodes at x = l. cond(K_ff) ~ 1e12.
struct GmshCantilever {
  TriMesh mesh;
  Lattice lat;
  BoundaryConditions bc{0};
};

GmshCantilever gmsh_cantilever() {
  GmshCantilever c;
  c.mesh = read_gmsh(std::string(LSMA_TEST_DATA) + "/cantilever_gmsh_v41.msh");
  FeModel fe = test::fe_model(ElementModel::lsma, PlaneState::stress);
  fe.thickness = 0.01;
  fe.region_material = {Material{"steel", 200e9, 0.22, 7800}};
  c.lat = map_fe_to_springs(c.mesh, fe).lattice;
  c.bc = BoundaryConditions(c.mesh.n_nodes());
  for (int dof = 0; dof < 3; ++dof) add_support(c.bc, c.mesh.node_groups.at("left"), dof, 0.0);
  add_total_load(c.bc, c.mesh.node_groups.at("right"), 0.0, 10.0, 0.0);
  return c;
}

#if defined(__SIZEOF_FLOAT128__)
using Quad = __float128;

// The exact answer of the lattice's own linear system K_ff d_f = f_f (K from
// assemble_lattice_stiffness, prescribed values zero) by another method than the solver's:
// banded Gaussian elimination without pivoting (K_ff is positive definite) in binary128
// (113-bit significand), DOFs ordered by node x so that the band is narrow. With
// cond(K_ff) ~ 1e12 its error is ~1e12 * 1e-34, far below a double's rounding. Returns d
// for every DOF (0 at the prescribed ones), and the residual scale || |K_ff| |d| ||_2.
struct QuadSolution {
  std::vector<Quad> d;
  double abs_k_abs_d = 0;
};

QuadSolution quad_reference(const Lattice& lat, const BoundaryConditions& bc) {
  const int n = lat.n_nodes(), nd = lat.dofs_per_node, N = nd * n;
  std::vector<char> fixed(N, 0);
  for (const auto& p : bc.prescribed) {
    EXPECT_EQ(p.value, 0.0);
    if (p.dof < nd) fixed[nd * p.node + p.dof] = 1;
  }
  std::vector<int> by_x(n);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::stable_sort(by_x.begin(), by_x.end(),
                   [&](int a, int b) { return lat.nodes.x0[a] < lat.nodes.x0[b]; });
  std::vector<int> pos(N, -1), dof_at;  // band position of a free DOF, and back
  for (int a : by_x)
    for (int k = 0; k < nd; ++k)
      if (!fixed[nd * a + k]) {
        pos[nd * a + k] = static_cast<int>(dof_at.size());
        dof_at.push_back(nd * a + k);
      }
  const int nf = static_cast<int>(dof_at.size());
  const Eigen::SparseMatrix<double> K = assemble_lattice_stiffness(lat);
  int bw = 0;
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      if (pos[it.row()] >= 0 && pos[c] >= 0) bw = std::max(bw, std::abs(pos[it.row()] - pos[c]));
  const int w = 2 * bw + 1;
  std::vector<Quad> A(static_cast<std::size_t>(nf) * w, 0), b(nf, 0);
  auto at = [&](int i, int j) -> Quad& { return A[static_cast<std::size_t>(i) * w + j - i + bw]; };
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      if (pos[it.row()] >= 0 && pos[c] >= 0) at(pos[it.row()], pos[c]) = it.value();
  for (int a = 0; a < n; ++a) {
    const double f[3] = {bc.fx[a], bc.fy[a], bc.moment[a]};
    for (int k = 0; k < nd; ++k)
      if (pos[nd * a + k] >= 0) b[pos[nd * a + k]] = f[k];
  }
  for (int p = 0; p < nf; ++p)
    for (int i = p + 1; i <= std::min(nf - 1, p + bw); ++i) {
      const Quad l = at(i, p) / at(p, p);
      if (l == 0) continue;
      for (int j = p + 1; j <= std::min(nf - 1, p + bw); ++j) at(i, j) -= l * at(p, j);
      b[i] -= l * b[p];
    }
  for (int i = nf - 1; i >= 0; --i) {
    for (int j = i + 1; j <= std::min(nf - 1, i + bw); ++j) b[i] -= at(i, j) * b[j];
    b[i] /= at(i, i);
  }
  QuadSolution out;
  out.d.assign(N, 0);
  for (int i = 0; i < nf; ++i) out.d[dof_at[i]] = b[i];
  std::vector<double> row(N, 0.0);
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      if (!fixed[it.row()] && !fixed[c])
        row[it.row()] += std::abs(it.value() * static_cast<double>(out.d[c]));
  double s = 0;
  for (double r : row) s += r * r;
  out.abs_k_abs_d = std::sqrt(s);
  return out;
}

// |f_f - K_ff d| / |f_f| of the doubles in d, formed in binary128 (products of doubles are
// exact there, and the sums lose nothing at this size).
double quad_relative_residual(const Lattice& lat, const BoundaryConditions& bc,
                              const StaticSolution& sol) {
  const int n = lat.n_nodes(), nd = lat.dofs_per_node, N = nd * n;
  std::vector<char> fixed(N, 0);
  for (const auto& p : bc.prescribed)
    if (p.dof < nd) fixed[nd * p.node + p.dof] = 1;
  std::vector<Quad> r(N, 0);
  std::vector<double> d(N, 0);
  for (int a = 0; a < n; ++a) {
    r[nd * a] = bc.fx[a], r[nd * a + 1] = bc.fy[a], d[nd * a] = sol.u[a], d[nd * a + 1] = sol.v[a];
    if (nd == 3) r[nd * a + 2] = bc.moment[a], d[nd * a + 2] = sol.phi[a];
  }
  const Eigen::SparseMatrix<double> K = assemble_lattice_stiffness(lat);
  for (int c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it)
      r[it.row()] -= static_cast<Quad>(it.value()) * d[c];
  double rr = 0, ff = 0;
  for (int g = 0; g < N; ++g)
    if (!fixed[g]) {
      rr += static_cast<double>(r[g] * r[g]);
      const double f = g % nd == 0   ? bc.fx[g / nd]
                       : g % nd == 1 ? bc.fy[g / nd]
                                     : bc.moment[g / nd];
      ff += f * f;
    }
  return std::sqrt(rr / ff);
}

// The refined solve returns the exact solution of its system rounded to double: every
// displacement within round-off of the binary128 answer (the plain LDLT solve misses the tip
// deflection by 1.1e-8 of itself, 5e7 times this tolerance).
TEST(StaticSolver, RefinedSolveOfAnUnstructuredCantileverIsTheRoundedExactSolution) {
  const GmshCantilever c = gmsh_cantilever();
  ASSERT_EQ(c.mesh.n_nodes(), 2442);
  const StaticSolution sol = solve_static(c.lat, c.bc);
  EXPECT_LE(sol.relative_residual, 1e-12);
  EXPECT_GE(sol.refinement_steps, 1);
  const QuadSolution ref = quad_reference(c.lat, c.bc);
  const double eps = std::numeric_limits<double>::epsilon();
  // Componentwise rounding of the refined hi + lo is at most eps/2 of each value; its own
  // error (relative residual ~1e-23) adds nothing visible. Checked normwise: eps |d|_inf.
  double d_max = 0, err_max = 0;
  for (int a = 0; a < c.mesh.n_nodes(); ++a) {
    const double got[3] = {sol.u[a], sol.v[a], sol.phi[a]};
    for (int k = 0; k < 3; ++k) {
      const Quad exact = ref.d[3 * a + k];
      d_max = std::max(d_max, std::abs(static_cast<double>(exact)));
      err_max = std::max(err_max, std::abs(static_cast<double>(got[k] - exact)));
    }
  }
  EXPECT_LE(err_max, eps * d_max);
  // The tip deflection (mean v over the free end): n rounded values and n - 1 additions in
  // double, each at most eps/2 of the sum.
  const auto& right = c.mesh.node_groups.at("right");
  double tip = 0;
  Quad tip_exact = 0;
  for (int a : right) {
    tip += sol.v[a];
    tip_exact += ref.d[3 * a + 1];
  }
  tip /= right.size();
  tip_exact /= right.size();
  EXPECT_NEAR(tip, static_cast<double>(tip_exact),
              right.size() * eps * std::abs(static_cast<double>(tip_exact)));
  // The doubles themselves cannot reach the target: their residual, formed exactly, is what
  // the solver reports, and it is bounded by rounding each value, eps/2 || |K| |d| || / |f|.
  const double f_norm = 10.0 / std::sqrt(static_cast<double>(right.size()));
  const double rounded = quad_relative_residual(c.lat, c.bc, sol);
  EXPECT_NEAR(sol.rounded_relative_residual, rounded, 1e-6 * rounded);
  EXPECT_LE(rounded, 0.5 * eps * ref.abs_k_abs_d / f_norm);
}

// Without refinement the LDLT answer is returned with its residual, not hidden: the reported
// figure is the binary128 residual of the doubles returned, and it is far above the target.
TEST(StaticSolver, UnrefinedResidualIsReportedHonestly) {
  const GmshCantilever c = gmsh_cantilever();
  StaticSolveOptions no_refinement;
  no_refinement.max_refinement_steps = 0;
  const StaticSolution sol = solve_static(c.lat, c.bc, no_refinement);
  EXPECT_EQ(sol.refinement_steps, 0);
  EXPECT_EQ(sol.relative_residual, sol.unrefined_relative_residual);
  EXPECT_EQ(sol.relative_residual, sol.rounded_relative_residual);  // lo = 0
  const double exact = quad_relative_residual(c.lat, c.bc, sol);
  EXPECT_NEAR(sol.relative_residual, exact, 1e-6 * exact);
  EXPECT_GT(sol.relative_residual, 1e-12);
}
#endif

// A residual above options.fail_residual after refinement is a SolveError that says so.
TEST(StaticSolver, ResidualAboveTheFailureBoundIsASolveError) {
  const GmshCantilever c = gmsh_cantilever();
  StaticSolveOptions strict;
  strict.max_refinement_steps = 0;  // the LDLT residual, ~1e-7
  strict.fail_residual = 1e-9;
  try {
    solve_static(c.lat, c.bc, strict);
    FAIL() << "expected a SolveError";
  } catch (const SolveError& e) {
    EXPECT_NE(std::string(e.what()).find("did not converge: relative residual"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lsma
