// Time-dependent boundary conditions of a dynamic analysis: loads that follow a time
// function, and DOFs driven by a displacement or velocity history.
#pragma once

#include <vector>

#include "lsma/bc/time_function.hpp"

namespace lsma {

/// Nodal forces (fx, fy [N], moment [N m], per listed node) times fn(t).
struct TimedLoad {
  std::vector<int> node;
  std::vector<double> fx, fy, moment;
  TimeFunction fn;
};

/// A DOF (0 u, 1 v, 2 phi) of a node set driven by a history:
///   displacement: d(t) = d(0) + amplitude (fn(t) - fn(0))
///   velocity:     d(t) = d(0) + amplitude * integral_0^t fn,   v(t) = amplitude fn(t).
struct PrescribedMotion {
  using Kind = MotionKind;  // core/vocabulary.hpp
  Kind kind = Kind::displacement;
  std::vector<int> nodes;
  int dof = 0;
  double amplitude = 0.0;
  TimeFunction fn;
};

}  // namespace lsma
