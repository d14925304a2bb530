// Scalar functions of time that scale loads and prescribed motions: constant, ramp, step,
// or a table (piecewise linear). Each also gives its exact integral from 0, so that a
// velocity history can be turned into the displacement it prescribes.
#pragma once

#include <string>
#include <vector>

#include "lsma/core/vocabulary.hpp"

namespace lsma {

struct TimeFunction {
  using Kind = TimeFunctionKind;  // core/vocabulary.hpp
  Kind kind = Kind::constant;
  double t0 = 0.0, t1 = 0.0;  // ramp: 0 before t0, linear to 1 at t1, 1 after; step: 1 from t0 [s]
  std::vector<double> times, values;  // table: strictly increasing times [s]; held constant outside

  double operator()(double t) const;
  /// integral of f from 0 to t.
  double integral(double t) const;

  static TimeFunction constant_one() { return {}; }
  static TimeFunction ramp(double t0, double t1) { return {Kind::ramp, t0, t1, {}, {}}; }
  static TimeFunction step(double t0) { return {Kind::step, t0, t0, {}, {}}; }
  static TimeFunction table(std::vector<double> t, std::vector<double> v) {
    return {Kind::table, 0.0, 0.0, std::move(t), std::move(v)};
  }
};

}  // namespace lsma
