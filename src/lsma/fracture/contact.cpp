#include "lsma/fracture/contact.hpp"

#include <algorithm>
#include <cmath>

namespace lsma {

namespace {
// The current chord of spring s, from i to j.
struct Chord {
  double x, y, l;
};
Chord chord(const Lattice& lat, int s, const double* u, const double* v) {
  const auto& nd = lat.nodes;
  const int i = lat.springs.i[s], j = lat.springs.j[s];
  const double cx = nd.x0[j] + u[j] - nd.x0[i] - u[i], cy = nd.y0[j] + v[j] - nd.y0[i] - v[i];
  return {cx, cy, std::hypot(cx, cy)};
}
}  // namespace

void BrokenSpringContact::add(const Lattice& lat, int s, double k_n, const double* u,
                              const double* v) {
  springs_.push_back(s);
  k_n_.push_back(std::max(0.0, k_n));
  length_.push_back(std::min(lat.springs.length0[s], chord(lat, s, u, v).l));
  fx_.push_back(0.0);
  fy_.push_back(0.0);
}

void BrokenSpringContact::add_forces(const Lattice& lat, const double* u, const double* v,
                                     double* fu, double* fv) {
  energy_ = 0;
  active_ = 0;
  for (std::size_t k = 0; k < springs_.size(); ++k) {
    const int s = springs_[k], i = lat.springs.i[s], j = lat.springs.j[s];
    const Chord c = chord(lat, s, u, v);
    fx_[k] = fy_[k] = 0.0;
    if (c.l >= length_[k] || c.l == 0.0) continue;
    const double overlap = length_[k] - c.l, f = k_n_[k] * overlap;
    fx_[k] = f * c.x / c.l;
    fy_[k] = f * c.y / c.l;
    fu[j] += fx_[k];
    fv[j] += fy_[k];
    fu[i] -= fx_[k];
    fv[i] -= fy_[k];
    energy_ += 0.5 * k_n_[k] * overlap * overlap;
    ++active_;
  }
}

double BrokenSpringContact::energy_at(const Lattice& lat, const double* u, const double* v) const {
  ExactSum energy, work;
  add_ledger_terms(lat, u, v, nullptr, energy, work);
  return energy.value();
}

void BrokenSpringContact::add_ledger_terms(const Lattice& lat, const double* u, const double* v,
                                           const std::vector<std::uint8_t>* counted,
                                           ExactSum& energy, ExactSum& work) const {
  for (std::size_t k = 0; k < springs_.size(); ++k) {
    const int s = springs_[k], i = lat.springs.i[s], j = lat.springs.j[s];
    if (counted && !(*counted)[s]) continue;
    // As add_forces: a contact acts while the chord is shorter than its length (and not zero,
    // where it has no direction).
    const double l = chord(lat, s, u, v).l;
    if (l < length_[k] && l != 0.0) {
      const double overlap = length_[k] - l;
      energy.add(0.5 * k_n_[k] * overlap * overlap);
    }
    if (fx_[k] != 0.0 || fy_[k] != 0.0) work.add(fx_[k] * (u[j] - u[i]) + fy_[k] * (v[j] - v[i]));
  }
}

void BrokenSpringContact::save_state(StateWriter& out) const {
  out.put("contact.springs", springs_);
  out.put("contact.k_n", k_n_);
  out.put("contact.length", length_);
  out.put("contact.fx", fx_);
  out.put("contact.fy", fy_);
  out.put("contact.energy", energy_);
  out.put("contact.active", active_);
}

void BrokenSpringContact::restore_state(const StateReader& in) {
  in.get("contact.springs", springs_);
  const long n = static_cast<long>(springs_.size());
  in.get("contact.k_n", k_n_, n);
  in.get("contact.length", length_, n);
  in.get("contact.fx", fx_, n);
  in.get("contact.fy", fy_, n);
  energy_ = in.get_double("contact.energy");
  active_ = in.get_int("contact.active");
}

}  // namespace lsma
