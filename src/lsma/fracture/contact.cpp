#include "lsma/fracture/contact.hpp"

#include <algorithm>
#include <cmath>

namespace lsma {

void BrokenSpringContact::add(int s, double k_n) {
  springs_.push_back(s);
  k_n_.push_back(std::max(0.0, k_n));
  fx_.push_back(0.0);
  fy_.push_back(0.0);
}

void BrokenSpringContact::add_forces(const Lattice& lat, const double* u, const double* v,
                                     double* fu, double* fv) {
  const auto& nd = lat.nodes;
  energy_ = 0;
  active_ = 0;
  for (std::size_t k = 0; k < springs_.size(); ++k) {
    const int s = springs_[k], i = lat.springs.i[s], j = lat.springs.j[s];
    const double cx = nd.x0[j] + u[j] - nd.x0[i] - u[i], cy = nd.y0[j] + v[j] - nd.y0[i] - v[i];
    const double l = std::hypot(cx, cy), L0 = lat.springs.length0[s];
    fx_[k] = fy_[k] = 0.0;
    if (l >= L0 || l == 0.0) continue;
    const double overlap = L0 - l, f = k_n_[k] * overlap;
    fx_[k] = f * cx / l;
    fy_[k] = f * cy / l;
    fu[j] += fx_[k];
    fv[j] += fy_[k];
    fu[i] -= fx_[k];
    fv[i] -= fy_[k];
    energy_ += 0.5 * k_n_[k] * overlap * overlap;
    ++active_;
  }
}

double BrokenSpringContact::dot_displacement(const Lattice& lat, const double* u,
                                             const double* v) const {
  double sum = 0;
  for (std::size_t k = 0; k < springs_.size(); ++k) {
    if (fx_[k] == 0.0 && fy_[k] == 0.0) continue;
    const int s = springs_[k], i = lat.springs.i[s], j = lat.springs.j[s];
    sum += fx_[k] * (u[j] - u[i]) + fy_[k] * (v[j] - v[i]);
  }
  return sum;
}

}  // namespace lsma
