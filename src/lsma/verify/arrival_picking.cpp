#include "lsma/verify/arrival_picking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lsma {

double cross_correlation_delay(const std::vector<double>& a, const std::vector<double>& b,
                               int min_lag, int max_lag) {
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (na == 0 || nb == 0) return nan;
  min_lag = std::max(min_lag, -(na - 1));
  max_lag = std::min(max_lag, nb - 1);
  if (max_lag - min_lag < 2) return nan;
  auto R = [&](int l) {
    // sum over n with 0 <= n < na and 0 <= n + l < nb
    const int n0 = std::max(0, -l), n1 = std::min(na, nb - l);
    double s = 0;
    for (int n = n0; n < n1; ++n) s += a[n] * b[n + l];
    return s;
  };
  int best = min_lag;
  double rbest = -std::numeric_limits<double>::infinity();
  std::vector<double> r(static_cast<std::size_t>(max_lag - min_lag + 1));
  for (int l = min_lag; l <= max_lag; ++l) {
    r[l - min_lag] = R(l);
    if (r[l - min_lag] > rbest) {
      rbest = r[l - min_lag];
      best = l;
    }
  }
  if (best == min_lag || best == max_lag) return nan;
  const double rm = r[best - 1 - min_lag], r0 = r[best - min_lag], rp = r[best + 1 - min_lag];
  const double curvature = rm - 2.0 * r0 + rp;
  if (!(curvature < 0)) return best;
  return best + 0.5 * (rm - rp) / curvature;
}

std::complex<double> dtft_at(const std::vector<double>& s, double dt, double omega) {
  std::complex<double> sum = 0;
  for (std::size_t n = 0; n < s.size(); ++n)
    sum += s[n] * std::polar(1.0, -omega * dt * static_cast<double>(n));
  return sum;
}

double phase_delay(const std::vector<double>& a, const std::vector<double>& b, double dt,
                   double omega, double reference_delay) {
  const double frac = std::arg(dtft_at(a, dt, omega) * std::conj(dtft_at(b, dt, omega))) / omega;
  const double period = 2.0 * M_PI / omega;
  return frac + period * std::round((reference_delay - frac) / period);
}

}  // namespace lsma
