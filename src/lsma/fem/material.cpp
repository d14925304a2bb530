#include "lsma/fem/material.hpp"

#include <cmath>

namespace lsma {

bool poisson_ratio_admissible(double nu, PlaneState p) {
  if (!std::isfinite(nu) || nu <= -1.0) return false;
  return p == PlaneState::stress ? nu <= 0.5 : nu < 0.5;
}

Eigen::Matrix3d elasticity_matrix(double E, double nu, PlaneState p) {
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();
  if (p == PlaneState::stress) {
    const double c = E / (1.0 - nu * nu);
    D << c, c * nu, 0.0, c * nu, c, 0.0, 0.0, 0.0, c * (1.0 - nu) / 2.0;
  } else {
    const double c = E / ((1.0 + nu) * (1.0 - 2.0 * nu));
    D << c * (1.0 - nu), c * nu, 0.0, c * nu, c * (1.0 - nu), 0.0, 0.0, 0.0,
        c * (1.0 - 2.0 * nu) / 2.0;
  }
  return D;
}

}  // namespace lsma
