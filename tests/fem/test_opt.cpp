// Felippa's optimal ANDES triangle (OPT). Physics checks from independent sources: the rigid
// motions, the constant-strain patch test and continuum energy, the closed-form edge-strain
// map that the rosette must invert, and the element's defining property -- in-plane pure
// bending of a rectangular two-triangle unit is exact for any aspect ratio (Felippa 2003).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "element_test_util.hpp"
#include "lsma/fem/andes_triangle.hpp"
#include "lsma/fem/fe_assembly.hpp"
#include "lsma/fem/material.hpp"

namespace lsma {
namespace {

using test::general_triangle;
using Vector9d = Eigen::Matrix<double, 9, 1>;

Matrix9d reference_element(PlaneState p = PlaneState::stress) {
  return opt_stiffness(general_triangle(), elasticity_matrix(70e9, 0.33, p), 0.01);
}

TEST(OptTriangle, IsSymmetricAndPositiveSemidefiniteInBothPlaneStates) {
  for (auto p : {PlaneState::stress, PlaneState::strain}) {
    const Matrix9d K = reference_element(p);
    EXPECT_LT((K - K.transpose()).norm(), 1e-14 * K.norm());
    EXPECT_GT(test::min_eigenvalue_relative(K), -1e-12);
  }
}

// Rank 6: the only zero-energy modes are the three rigid motions; no equal-rotation mode.
TEST(OptTriangle, HasRankSix) {
  for (auto p : {PlaneState::stress, PlaneState::strain})
    EXPECT_EQ(test::numerical_rank(reference_element(p)), 6);
}

TEST(OptTriangle, RigidMotionsAreTheNullSpaceAndUniformPhiCarriesEnergy) {
  const Corners c = general_triangle();
  const Matrix9d K = reference_element();
  const double scale = K.norm();
  EXPECT_LT(test::rigid_mode_residual(c, K), 1e-12);
  const Vector9d phi = test::mode_equal_rotation();
  EXPECT_GT(phi.dot(K * phi), 1e-4 * scale);
  // Hence the block rows do not sum to zero (paper Eq. 19 fails for OPT).
  Eigen::Matrix3d row_sum = Eigen::Matrix3d::Zero();
  for (int b = 0; b < 3; ++b) row_sum += K.block<3, 3>(0, 3 * b);
  EXPECT_GT(row_sum.norm(), 1e-3 * (K.block<3, 3>(0, 0).norm()));
}

// Linear fields with phi = their rotation: exact continuum energy (the higher-order part
// sees no deviatoric rotation, the basic part is exact for constant strain).
TEST(OptTriangle, ConstantStrainEnergyMatchesContinuum) {
  for (auto p : {PlaneState::stress, PlaneState::strain})
    EXPECT_LT(test::constant_strain_energy_error(opt_stiffness, p), 1e-11);
}

TEST(OptTriangle, PassesConstantStrainPatchTest) {
  for (auto p : {PlaneState::stress, PlaneState::strain})
    EXPECT_LT(test::patch_test_interior_error(ElementModel::opt, p), 1e-10);
}

// The rosette Te must invert the closed-form map from Cartesian to edge strains,
// eps_edge = (dx^2 exx + dy^2 eyy + dx dy gxy) / L^2 along edges 2-1, 3-2, 1-3.
TEST(OptTriangle, RosetteInvertsTheEdgeStrainMap) {
  const Corners c = general_triangle();
  Eigen::Matrix3d to_edges;
  const int edges[3][2] = {{1, 0}, {2, 1}, {0, 2}};
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector2d d = c[edges[e][0]] - c[edges[e][1]];
    to_edges.row(e) << d.x() * d.x(), d.y() * d.y(), d.x() * d.y();
    to_edges.row(e) /= d.squaredNorm();
  }
  EXPECT_LT((andes_rosette(c) * to_edges - Eigen::Matrix3d::Identity()).norm(), 1e-13);
}

// The element's defining property: u = k x y, v = -k (x^2 + nu y^2) / 2, phi = -k x is pure
// bending (sigma_xx = E k y, plane stress); a rectangle of two triangles, either diagonal,
// any aspect ratio, stores exactly E k^2 t b^3 a / 24. Allman's triangle does not.
TEST(OptTriangle, PureBendingOfARectangularUnitIsExactForAnyAspectRatio) {
  for (double nu : {0.0, 0.22, 0.3})
    for (double aspect : {0.1, 0.5, 1.0, 4.0})
      for (int diagonal = 0; diagonal < 2; ++diagonal) {
        const double E = 200e9, t = 0.01, k = 1e-3, a = 1.0, b = aspect;
        const Eigen::Matrix3d D = elasticity_matrix(E, nu, PlaneState::stress);
        const Eigen::Vector2d p[4] = {
            {-a / 2, -b / 2}, {a / 2, -b / 2}, {a / 2, b / 2}, {-a / 2, b / 2}};
        const int tris[2][2][3] = {{{0, 1, 2}, {0, 2, 3}}, {{0, 1, 3}, {1, 2, 3}}};
        double energy_opt = 0, energy_allman = 0;
        for (const auto& t3 : tris[diagonal]) {
          const Corners c = {p[t3[0]], p[t3[1]], p[t3[2]]};
          Vector9d d;
          for (int q = 0; q < 3; ++q) {
            const double x = c[q].x(), y = c[q].y();
            d.segment<3>(3 * q) << k * x * y, -0.5 * k * (x * x + nu * y * y), -k * x;
          }
          energy_opt += 0.5 * d.dot(opt_stiffness(c, D, t) * d);
          energy_allman += 0.5 * d.dot(allman_stiffness(c, D, t) * d);
        }
        const double exact = E * k * k * t * b * b * b * a / 24.0;
        EXPECT_NEAR(energy_opt / exact, 1.0, 1e-10) << "nu " << nu << " aspect " << aspect;
        if (aspect < 1) {
          EXPECT_GT(energy_allman / exact, 1.01);
        }
      }
}

// alpha_b = 0, beta1..9 = 0 (beta0 = 1 is then inert: every Q vanishes) gives the CST matrix
// with zero phi rows and columns -- the CST has no drilling stiffness at all.
TEST(OptTriangle, CstSignatureReproducesTheCstMatrixWithNoDrillingStiffness) {
  const Corners c = general_triangle();
  const Eigen::Matrix3d D = elasticity_matrix(70e9, 0.33, PlaneState::strain);
  const Matrix9d K = andes_stiffness(c, D, 0.01, cst_signature());
  const Matrix6d k6 = cst_stiffness(c, D, 0.01);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      EXPECT_LT(((K.block<2, 2>(3 * a, 3 * b) - k6.block<2, 2>(2 * a, 2 * b)).norm()),
                1e-13 * k6.norm());
      EXPECT_EQ((K.block<3, 1>(3 * a, 3 * b + 2).norm()), 0.0);
      EXPECT_EQ((K.block<1, 3>(3 * a + 2, 3 * b).norm()), 0.0);
    }
  EXPECT_EQ(andes_higher_order_stiffness(c, D, 0.01, cst_signature()).norm(), 0.0);
}

// What the defining property does not give: on a strip one or a few elements deep, the exact
// pure-bending field (the 2D elasticity solution, u = k x y, v = -k (x^2 + nu y^2) / 2,
// phi = -k x) is not the discrete solution. Its residual K d* at interior nodes does not
// vanish: in the drilling moments when the cells are cut one way, in the forces with
// alternating diagonals. So the discrete solution differs, and the strip is more flexible
// than the exact solution -- by 3.5-5 % on one layer of long cells, much less on four. Dense
// assembly of opt_stiffness here (no lattice); end moment M applied as
// +-M/h (one layer, consistent) or linearly lumped (four layers), left end u = v = 0.
struct StripBending {
  double tip_ratio;  // FE tip deflection / (M l^2 / (2 E I))
  double
      max_residual;  // largest |K d*| at interior nodes, over E k h t h (u, v) or E k h t h^2 (phi)
};

StripBending opt_strip_in_pure_bending(int nx, int ny, bool alternating) {
  const double l = 1.0, h = 0.01, t = 0.01, E = 200e9, nu = 0.22, k = 1e-3;
  const Eigen::Matrix3d D = elasticity_matrix(E, nu, PlaneState::stress);
  const int nn = (nx + 1) * (ny + 1);
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  auto X = [&](int n) {
    return Eigen::Vector2d(l * (n % (nx + 1)) / nx, h * (n / (nx + 1)) / ny - h / 2);
  };
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * nn, 3 * nn);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const bool up = !alternating || (i + j) % 2 == 0;
      const int tris[2][3] = {{a, b, up ? c : d}, {up ? a : b, c, d}};
      for (const auto& T : tris) {
        const Matrix9d ke = opt_stiffness({X(T[0]), X(T[1]), X(T[2])}, D, t);
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q)
            K.block<3, 3>(3 * T[p], 3 * T[q]) += ke.block<3, 3>(3 * p, 3 * q);
      }
    }
  StripBending r{};
  Eigen::VectorXd exact(3 * nn);
  for (int n = 0; n < nn; ++n) {
    const double x = X(n).x(), y = X(n).y();
    exact.segment<3>(3 * n) << k * x * y, -0.5 * k * (x * x + nu * y * y), -k * x;
  }
  const Eigen::VectorXd residual = K * exact;
  const double f_scale = E * k * h * t * h;
  for (int n = 0; n < nn; ++n) {
    const int i = n % (nx + 1);
    if (i == 0 || i == nx) continue;
    r.max_residual = std::max({r.max_residual, std::abs(residual[3 * n]) / f_scale,
                               std::abs(residual[3 * n + 1]) / f_scale,
                               std::abs(residual[3 * n + 2]) / (f_scale * h)});
  }
  // End moment: sigma = M y / I lumped to the tip nodes; M is what they carry.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(3 * nn);
  double M = 0;
  for (int j = 0; j <= ny; ++j) {
    const int n = id(nx, j);
    const double w = (j == 0 || j == ny) ? 0.5 : 1.0, y = X(n).y();
    f[3 * n] = -y * w;
    M += y * y * w;
  }
  std::vector<int> free;
  for (int n = 0; n < nn; ++n)
    for (int c = 0; c < 3; ++c)
      if (n % (nx + 1) != 0 || c == 2) free.push_back(3 * n + c);
  Eigen::MatrixXd Kf(free.size(), free.size());
  Eigen::VectorXd ff(free.size());
  for (std::size_t p = 0; p < free.size(); ++p) {
    ff[p] = f[free[p]];
    for (std::size_t q = 0; q < free.size(); ++q) Kf(p, q) = K(free[p], free[q]);
  }
  const Eigen::VectorXd x = Kf.ldlt().solve(ff);
  double tip = 0;
  for (std::size_t p = 0; p < free.size(); ++p)
    if (free[p] % 3 == 1 && (free[p] / 3) % (nx + 1) == nx) tip += x[p] / (ny + 1);
  const double I = t * h * h * h / 12;
  r.tip_ratio = tip / (M * l * l / (2 * E * I));
  return r;
}

TEST(OptTriangle, ExactBendingIsNotTheDiscreteSolutionOfAThinStrip) {
  for (bool alternating : {false, true}) {
    const StripBending one =
        opt_strip_in_pure_bending(19, 1, alternating);  // 19 x 1 cells, aspect 5.3
    EXPECT_GT(one.max_residual, 0.1) << alternating;
    EXPECT_GT(one.tip_ratio, 1.03) << alternating;
    EXPECT_LT(one.tip_ratio, 1.06) << alternating;
    const StripBending four = opt_strip_in_pure_bending(19, 4, alternating);
    EXPECT_LT(std::abs(four.tip_ratio - 1.0), 5e-3) << alternating;
    std::printf(
        "opt strip in pure bending, %s diagonals: 19x1 cells tip ratio %.4f (exact-field residual "
        "%.3f), 19x4 %.4f\n",
        alternating ? "alternating" : "one-way", one.tip_ratio, one.max_residual, four.tip_ratio);
  }
  // One layer, alternating: the error grows with the cells' aspect ratio l / (nx h).
  double previous = 1.0;
  for (int nx : {100, 50, 19, 4}) {
    const double ratio = opt_strip_in_pure_bending(nx, 1, true).tip_ratio;
    EXPECT_GT(ratio, previous) << nx;
    std::printf("opt strip in pure bending, one layer of %d cells (aspect %.2f): tip ratio %.4f\n",
                nx, 100.0 / nx, ratio);
    previous = ratio;
  }
}

TEST(OptTriangle, OptSignatureFollowsFelippa) {
  const AndesSignature s = opt_signature(elasticity_matrix(1.0, 0.3, PlaneState::stress));
  EXPECT_EQ(s.alpha_b, 1.5);
  EXPECT_NEAR(s.beta0, 0.5 * (1 - 4 * 0.09), 1e-15);
  // Plane strain: the in-plane Poisson ratio nu / (1 - nu) = 0.6 gives a negative value, floored.
  EXPECT_EQ(opt_signature(elasticity_matrix(1.0, 0.375, PlaneState::strain)).beta0, 0.01);
  const std::array<double, 9> beta = {1, 2, 1, 0, 1, -1, -1, -1, -2};
  EXPECT_EQ(s.beta, beta);
}

}  // namespace
}  // namespace lsma
