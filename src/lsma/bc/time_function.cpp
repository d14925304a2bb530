#include "lsma/bc/time_function.hpp"

#include <algorithm>

#include "lsma/core/error.hpp"

namespace lsma {

double TimeFunction::operator()(double t) const {
  switch (kind) {
    case Kind::constant:
      return 1.0;
    case Kind::step:
      return t >= t0 ? 1.0 : 0.0;
    case Kind::ramp:
      if (t <= t0) return 0.0;
      if (t >= t1) return 1.0;
      return (t - t0) / (t1 - t0);
    case Kind::table: {
      LSMA_ASSERT(!times.empty() && times.size() == values.size());
      if (t <= times.front()) return values.front();
      if (t >= times.back()) return values.back();
      const auto k =
          static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
      const double w = (t - times[k - 1]) / (times[k] - times[k - 1]);
      return (1 - w) * values[k - 1] + w * values[k];
    }
  }
  return 0.0;
}

namespace {

// Integral from a to b (a <= b) of f, which is linear between the breakpoints x.
double integrate_piecewise_linear(const std::vector<double>& x, double a, double b,
                                  const TimeFunction& f) {
  // Breakpoints inside (a, b) split the interval into linear pieces: trapezoids are exact.
  std::vector<double> pts = {a};
  for (double xi : x)
    if (xi > a && xi < b) pts.push_back(xi);
  pts.push_back(b);
  double s = 0;
  for (std::size_t k = 1; k < pts.size(); ++k)
    s += 0.5 * (f(pts[k - 1]) + f(pts[k])) * (pts[k] - pts[k - 1]);
  return s;
}

}  // namespace

double TimeFunction::integral(double t) const {
  if (t <= 0) return 0.0;
  switch (kind) {
    case Kind::constant:
      return t;
    case Kind::step:
      return std::max(0.0, t - std::max(t0, 0.0));
    case Kind::ramp:
      return integrate_piecewise_linear({t0, t1}, 0.0, t, *this);
    case Kind::table:
      return integrate_piecewise_linear(times, 0.0, t, *this);
  }
  return 0.0;
}

}  // namespace lsma
