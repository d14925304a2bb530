#include "lsma/verify/elastica.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>

namespace lsma {

namespace {

using State = std::array<double, 4>;  // theta, theta', x, y

State rhs(const State& z, double q0, double X, double Y) {
  return {z[1], -q0 * (std::cos(z[0]) * (X - z[2]) + std::sin(z[0]) * (Y - z[3])), std::cos(z[0]),
          std::sin(z[0])};
}

// Integrates from s = 0 to 1; returns the end state and optionally the axis.
State shoot(const Eigen::Vector3d& p, double q0, int steps, std::vector<double>* xs = nullptr,
            std::vector<double>* ys = nullptr, int every = 1) {
  State z = {0.0, p[0], 0.0, 0.0};
  const double h = 1.0 / steps;
  if (xs) {
    xs->assign(1, 0.0);
    ys->assign(1, 0.0);
  }
  for (int k = 0; k < steps; ++k) {
    auto add = [](const State& a, const State& b, double w) {
      State r;
      for (int c = 0; c < 4; ++c) r[c] = a[c] + w * b[c];
      return r;
    };
    const State k1 = rhs(z, q0, p[1], p[2]);
    const State k2 = rhs(add(z, k1, h / 2), q0, p[1], p[2]);
    const State k3 = rhs(add(z, k2, h / 2), q0, p[1], p[2]);
    const State k4 = rhs(add(z, k3, h), q0, p[1], p[2]);
    for (int c = 0; c < 4; ++c) z[c] += h / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
    if (xs && (k + 1) % every == 0) {
      xs->push_back(z[2]);
      ys->push_back(z[3]);
    }
  }
  return z;
}

Eigen::Vector3d residual(const Eigen::Vector3d& p, double q0, int steps) {
  const State z = shoot(p, q0, steps);
  return {z[1], z[2] - p[1], z[3] - p[2]};
}

Eigen::Vector3d newton(Eigen::Vector3d p, double q0, int steps) {
  for (int it = 0; it < 50; ++it) {
    const Eigen::Vector3d r = residual(p, q0, steps);
    if (r.norm() < 1e-13) return p;
    Eigen::Matrix3d J;
    for (int c = 0; c < 3; ++c) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp[c] = 1e-7;
      J.col(c) = (residual(p + dp, q0, steps) - residual(p - dp, q0, steps)) / 2e-7;
    }
    p -= J.partialPivLu().solve(r);
  }
  if (residual(p, q0, steps).norm() > 1e-9)
    throw std::runtime_error("elastica: shooting did not converge at q0 = " + std::to_string(q0));
  return p;
}

}  // namespace

std::vector<ElasticaPoint> follower_elastica(const std::vector<double>& q0_levels, int rk_steps,
                                             double dq, int shape_points) {
  std::vector<ElasticaPoint> out;
  Eigen::Vector3d p(0.0, 1.0, 0.0);  // unloaded: straight beam, tip at (1, 0)
  double q = 0.0;
  const int every = std::max(1, rk_steps / (shape_points - 1));
  for (double target : q0_levels) {
    while (q < target) {  // continuation
      const double next = std::min(target, q + dq);
      // First-order predictor is not needed at these step sizes; Newton from the last point.
      p = newton(p, next, rk_steps);
      q = next;
    }
    p = newton(p, target, rk_steps);
    ElasticaPoint e;
    e.q0 = target;
    const State z = shoot(p, target, rk_steps, &e.x, &e.y, every);
    e.tip_x = z[2];
    e.tip_y = z[3];
    e.tip_rotation = z[0];
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace lsma
