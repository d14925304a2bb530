// Reference for the follower-load cantilever (paper §6.2, docs/model.md §9): the inextensible
// elastica under a uniform follower load q (per unit length, always normal to the axis),
// clamped at s = 0 and free at s = l. In units of l, with q0 = q l^3 / EI:
//   x' = cos(theta), y' = sin(theta),
//   theta'' = -q0 [cos(theta) (x(1) - x) + sin(theta) (y(1) - y)],
//   theta(0) = 0, x(0) = y(0) = 0, theta'(1) = 0.
// Solved by shooting on (theta'(0), x(1), y(1)) with a classical Runge-Kutta integration
// and Newton's method, continued in q0 from the unloaded beam. Independent of the lattice.
#pragma once

#include <vector>

namespace lsma {

struct ElasticaPoint {
  double q0;
  double tip_x, tip_y;       // tip position / l (undeformed tip at (1, 0))
  double tip_rotation;       // theta(1) [rad]
  std::vector<double> x, y;  // the deformed axis / l at equally spaced s (for plots)
};

/// Solutions at each requested q0 (ascending), continuation steps of at most dq.
/// `rk_steps` RK4 steps along the length; `shape_points` points of the returned axis.
std::vector<ElasticaPoint> follower_elastica(const std::vector<double>& q0_levels,
                                             int rk_steps = 2000, double dq = 0.25,
                                             int shape_points = 101);

}  // namespace lsma
