// Contact of broken springs (docs/model.md §6: a broken spring loses tension, shear and angle
// resistance but still resists interpenetration). A broken spring whose current chord l is
// shorter than L0 pushes its ends apart with k_n (L0 - l) along the chord: a central pair of
// forces, so momentum and angular momentum are kept, and it derives from the energy
// 1/2 k_n (L0 - l)^2 (kept in the ledger's elastic term). k_n = n^T S n, the spring's own
// normal stiffness (docs/model.md §4) when intact, floored at 0. The loop is serial over the
// broken springs in the order they broke: deterministic, and cheap next to the force kernel.
#pragma once

#include <vector>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

class BrokenSpringContact {
 public:
  /// Starts acting on spring s (call when it breaks) with normal stiffness k_n [N/m].
  void add(int s, double k_n);
  /// Adds the contact forces at displacements (u, v) to fu, fv. Remembers them and their
  /// energy for the ledger (energy(), power_against()).
  void add_forces(const Lattice& lat, const double* u, const double* v, double* fu, double* fv);
  /// Contact energy of the last add_forces [J].
  double energy() const { return energy_; }
  /// sum over contact forces of f . d at displacements (u, v) -- what the ledger's
  /// -1/2 f . d formula, exact for the linear springs only, must not count.
  double dot_displacement(const Lattice& lat, const double* u, const double* v) const;
  int size() const { return static_cast<int>(springs_.size()); }
  int active() const { return active_; }

 private:
  std::vector<int> springs_;
  std::vector<double> k_n_;
  std::vector<double> fx_, fy_;  // force on node j of each broken spring, last add_forces
  double energy_ = 0;
  int active_ = 0;
};

}  // namespace lsma
