#include "lsma/fem/andes_triangle.hpp"

#include <algorithm>

namespace lsma {

namespace {

// Felippa's side projections x_ij = x_i - x_j, y_ij = y_i - y_j, corners 1, 2, 3 = c[0..2].
struct Projections {
  const Corners& c;
  double x(int i, int j) const { return c[i - 1].x() - c[j - 1].x(); }
  double y(int i, int j) const { return c[i - 1].y() - c[j - 1].y(); }
  double len2(int i, int j) const { return x(i, j) * x(i, j) + y(i, j) * y(i, j); }
};

// Corner k (1-based) and the next two corners in counter-clockwise order.
struct Cycle {
  int i, j, m;
};
constexpr Cycle cycle(int k) { return {k, k % 3 + 1, (k + 1) % 3 + 1}; }

}  // namespace

AndesSignature opt_signature(const Eigen::Matrix3d& D) {
  const double nu = D(0, 1) / D(0, 0);
  AndesSignature s;
  s.alpha_b = opt_alpha_b;
  s.beta0 = std::max(0.5 * (1.0 - 4.0 * nu * nu), 0.01);
  s.beta = {1.0, 2.0, 1.0, 0.0, 1.0, -1.0, -1.0, -1.0, -2.0};
  return s;
}

AndesSignature cst_signature() {
  AndesSignature s;
  s.alpha_b = 0.0;
  s.beta0 = 1.0;
  return s;
}

Eigen::Matrix<double, 3, 9> andes_basic_strain(const Corners& c, double alpha_b) {
  const Projections p{c};
  const double two_a = 2.0 * triangle_area(c);
  Eigen::Matrix<double, 3, 9> B = Eigen::Matrix<double, 3, 9>::Zero();
  for (int k = 1; k <= 3; ++k) {
    const auto [i, j, m] = cycle(k);
    const int col = 3 * (k - 1);
    // The CST part: b_k = y_jm, c_k = x_mj.
    B(0, col) = p.y(j, m);
    B(1, col + 1) = p.x(m, j);
    B(2, col) = p.x(m, j);
    B(2, col + 1) = p.y(j, m);
    // The corner moment of a constant stress lumped by the quadratic edge normal
    // displacement (Allman's for alpha_b = 1), scaled by alpha_b.
    B(0, col + 2) = alpha_b / 6.0 * p.y(j, m) * (p.y(i, m) - p.y(j, i));
    B(1, col + 2) = alpha_b / 6.0 * p.x(m, j) * (p.x(m, i) - p.x(i, j));
    B(2, col + 2) = alpha_b / 3.0 * (p.x(m, i) * p.y(i, m) - p.x(i, j) * p.y(j, i));
  }
  return B / two_a;
}

Eigen::Matrix<double, 3, 9> andes_deviatoric_rotations(const Corners& c) {
  const Projections p{c};
  const double four_a = 4.0 * triangle_area(c);
  // omega_0 = (dv/dx - du/dy) / 2 of the CST field; row r gives phi_r - omega_0.
  Eigen::Matrix<double, 1, 9> minus_omega0 = Eigen::Matrix<double, 1, 9>::Zero();
  for (int k = 1; k <= 3; ++k) {
    const auto [i, j, m] = cycle(k);
    static_cast<void>(i);
    minus_omega0(3 * (k - 1)) = p.x(m, j) / four_a;
    minus_omega0(3 * (k - 1) + 1) = p.y(m, j) / four_a;
  }
  Eigen::Matrix<double, 3, 9> T;
  for (int r = 0; r < 3; ++r) {
    T.row(r) = minus_omega0;
    T(r, 3 * r + 2) = 1.0;
  }
  return T;
}

Eigen::Matrix3d andes_rosette(const Corners& c) {
  const Projections p{c};
  const double a = triangle_area(c);
  Eigen::Matrix3d Te;
  // Column e is the edge (j, i) of cycle e + 1: edges 2-1, 3-2, 1-3 (Felippa 2003, Eq. 12).
  for (int e = 0; e < 3; ++e) {
    const auto [i, j, m] = cycle(e + 1);
    Te(0, e) = p.y(j, m) * p.y(i, m);
    Te(1, e) = p.x(j, m) * p.x(i, m);
    Te(2, e) = p.y(j, m) * p.x(m, i) + p.x(m, j) * p.y(i, m);
    Te.col(e) *= p.len2(j, i);
  }
  return Te / (4.0 * a * a);
}

std::array<Eigen::Matrix3d, 3> andes_corner_strain_matrices(const Corners& c,
                                                            const AndesSignature& sig) {
  const Projections p{c};
  const double f = 2.0 * triangle_area(c) / 3.0;
  const auto& b = sig.beta;
  // Felippa 2003, Eq. 29 (1-based beta indices), rows scaled by the edges 2-1, 3-2, 1-3.
  const int idx[3][3][3] = {{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}},
                            {{9, 7, 8}, {3, 1, 2}, {6, 4, 5}},
                            {{5, 6, 4}, {8, 9, 7}, {2, 3, 1}}};
  const double inv_len2[3] = {1.0 / p.len2(2, 1), 1.0 / p.len2(3, 2), 1.0 / p.len2(1, 3)};
  std::array<Eigen::Matrix3d, 3> Q;
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s) Q[k](r, s) = f * inv_len2[r] * b[idx[k][r][s] - 1];
  return Q;
}

Matrix9d andes_basic_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness,
                               double alpha_b) {
  const Eigen::Matrix<double, 3, 9> B = andes_basic_strain(c, alpha_b);
  return thickness * triangle_area(c) * B.transpose() * D * B;
}

Matrix9d andes_higher_order_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness,
                                      const AndesSignature& sig) {
  const Eigen::Matrix3d Te = andes_rosette(c);
  const Eigen::Matrix3d E = Te.transpose() * D * Te;
  const auto Q = andes_corner_strain_matrices(c, sig);
  // The corner strains vary linearly; the edge-midpoint rule integrates their energy exactly.
  Eigen::Matrix3d k_theta = Eigen::Matrix3d::Zero();
  for (int e = 0; e < 3; ++e) {
    const Eigen::Matrix3d Qm = 0.5 * (Q[e] + Q[(e + 1) % 3]);
    k_theta += Qm.transpose() * E * Qm;
  }
  k_theta *= thickness * triangle_area(c);
  const Eigen::Matrix<double, 3, 9> T = andes_deviatoric_rotations(c);
  return 0.75 * sig.beta0 * T.transpose() * k_theta * T;
}

Matrix9d andes_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness,
                         const AndesSignature& sig) {
  Matrix9d K = andes_basic_stiffness(c, D, thickness, sig.alpha_b) +
               andes_higher_order_stiffness(c, D, thickness, sig);
  return 0.5 * (K + K.transpose());  // exact symmetry
}

Matrix9d opt_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness) {
  return andes_stiffness(c, D, thickness, opt_signature(D));
}

}  // namespace lsma
