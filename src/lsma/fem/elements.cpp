#include "lsma/fem/elements.hpp"

namespace lsma {

double triangle_area(const Corners& c) {
  return 0.5 * ((c[1].x() - c[0].x()) * (c[2].y() - c[0].y()) -
                (c[2].x() - c[0].x()) * (c[1].y() - c[0].y()));
}

namespace {

// Gradients of the area coordinates: dL_k/dx = b_k / (2A), dL_k/dy = c_k / (2A),
// with b_k = y_{k+1} - y_{k+2}, c_k = x_{k+2} - x_{k+1} (indices cyclic).
struct AreaCoordGradients {
  std::array<double, 3> dx, dy;
};

AreaCoordGradients area_coordinate_gradients(const Corners& c) {
  const double two_a = 2.0 * triangle_area(c);
  AreaCoordGradients g{};
  for (int k = 0; k < 3; ++k) {
    const auto& p1 = c[(k + 1) % 3];
    const auto& p2 = c[(k + 2) % 3];
    g.dx[k] = (p1.y() - p2.y()) / two_a;
    g.dy[k] = (p2.x() - p1.x()) / two_a;
  }
  return g;
}

}  // namespace

Matrix6d cst_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness) {
  const auto g = area_coordinate_gradients(c);
  Eigen::Matrix<double, 3, 6> B = Eigen::Matrix<double, 3, 6>::Zero();
  for (int k = 0; k < 3; ++k) {
    B(0, 2 * k) = g.dx[k];
    B(1, 2 * k + 1) = g.dy[k];
    B(2, 2 * k) = g.dy[k];
    B(2, 2 * k + 1) = g.dx[k];
  }
  return thickness * triangle_area(c) * B.transpose() * D * B;
}

Matrix12d lst_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness) {
  const auto g = area_coordinate_gradients(c);
  const double area = triangle_area(c);
  // Mid-side quadrature points in area coordinates; weight A/3 each (exact to degree 2).
  const double pts[3][3] = {{0.5, 0.5, 0.0}, {0.0, 0.5, 0.5}, {0.5, 0.0, 0.5}};
  Matrix12d K = Matrix12d::Zero();
  for (const auto& L : pts) {
    // dN/dL_k for N_k = L_k(2L_k - 1) and N_{mid(a,b)} = 4 L_a L_b.
    std::array<double, 6> dndx{}, dndy{};
    for (int k = 0; k < 3; ++k) {
      const double d = 4.0 * L[k] - 1.0;
      dndx[k] = d * g.dx[k];
      dndy[k] = d * g.dy[k];
    }
    for (int m = 0; m < 3; ++m) {  // mid node m sits on edge (m, m+1)
      const int a = m, b = (m + 1) % 3;
      dndx[3 + m] = 4.0 * (L[a] * g.dx[b] + L[b] * g.dx[a]);
      dndy[3 + m] = 4.0 * (L[a] * g.dy[b] + L[b] * g.dy[a]);
    }
    Eigen::Matrix<double, 3, 12> B = Eigen::Matrix<double, 3, 12>::Zero();
    for (int n = 0; n < 6; ++n) {
      B(0, 2 * n) = dndx[n];
      B(1, 2 * n + 1) = dndy[n];
      B(2, 2 * n) = dndy[n];
      B(2, 2 * n + 1) = dndx[n];
    }
    K += (thickness * area / 3.0) * B.transpose() * D * B;
  }
  return K;
}

Matrix12x9d allman_transform(const Corners& c) {
  Matrix12x9d T = Matrix12x9d::Zero();
  for (int k = 0; k < 3; ++k) {  // corner rows are the identity on (u, v)
    T(2 * k, 3 * k) = 1.0;
    T(2 * k + 1, 3 * k + 1) = 1.0;
  }
  for (int m = 0; m < 3; ++m) {
    const int a = m, b = (m + 1) % 3;
    const double dx = c[b].x() - c[a].x();
    const double dy = c[b].y() - c[a].y();
    const int ru = 2 * (3 + m), rv = ru + 1;
    T(ru, 3 * a) = 0.5;
    T(ru, 3 * b) = 0.5;
    T(ru, 3 * a + 2) = -dy / 8.0;
    T(ru, 3 * b + 2) = dy / 8.0;
    T(rv, 3 * a + 1) = 0.5;
    T(rv, 3 * b + 1) = 0.5;
    T(rv, 3 * a + 2) = dx / 8.0;
    T(rv, 3 * b + 2) = -dx / 8.0;
  }
  return T;
}

Matrix9d allman_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness) {
  const Matrix12x9d T = allman_transform(c);
  Matrix9d K = T.transpose() * lst_stiffness(c, D, thickness) * T;
  return 0.5 * (K + K.transpose());  // exact symmetry; the products differ only by round-off
}

}  // namespace lsma
