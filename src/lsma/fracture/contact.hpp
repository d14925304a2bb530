// Contact of broken springs (docs/model.md §6: a broken spring loses tension, shear and angle
// resistance but still resists interpenetration; docs/fracture.md §3).
//
// The potential. A broken spring s with current chord l pushes its ends apart when l falls
// below its contact length l_c, with the energy
//   psi_s = 1/2 k_n (l_c - l)^2  for l < l_c,   0 otherwise,
// and the forces minus its gradient: a central pair k_n (l_c - l) along the chord, so
// momentum and angular momentum are kept. k_n = n^T S n is the spring's own normal stiffness
// (docs/model.md §4) when intact, floored at 0. The contact length is fixed when the spring
// leaves the lattice: l_c = min(L0, l at that moment). A spring broken by tension (l > L0)
// touches again at its reference length; a spring released while compressed (its triangles
// gone, fracture/fracture.hpp) starts from the overlap it has. Either way psi_s = 0 at the
// moment of release: contact adds no energy from nothing (with l_c = L0 a released spring
// compressed by delta would gain 1/2 k_n delta^2 at once, and the ledger's fracture term
// would run backwards by as much).
//
// The ledger counts psi as elastic energy, summed exactly (core/exact_sum.hpp). The force loop
// is serial over the broken springs in the order they broke: deterministic, and cheap next to
// the force kernel.
#pragma once

#include <cstdint>
#include <vector>

#include "lsma/core/exact_sum.hpp"
#include "lsma/core/state_archive.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

class BrokenSpringContact {
 public:
  /// Starts acting on spring s (call when it breaks or is released) with normal stiffness
  /// k_n [N/m] and contact length min(L0, chord) at the displacements (u, v) of that moment.
  void add(const Lattice& lat, int s, double k_n, const double* u, const double* v);
  /// Adds the contact forces at displacements (u, v) to fu, fv. Remembers them (for the
  /// ledger's f . d, add_ledger_terms) and their energy (energy()).
  void add_forces(const Lattice& lat, const double* u, const double* v, double* fu, double* fv);
  /// The contact energy sum psi_s at displacements (u, v) [J] (forces are minus its gradient).
  double energy_at(const Lattice& lat, const double* u, const double* v) const;
  /// The ledger's contact terms, added exactly: psi_s at (u, v) to `energy`, and the sum of the
  /// last add_forces' f . d at (u, v) to `work` (what the linear springs' -1/2 f . d formula
  /// must not count), for the contacts whose spring s has counted[s] != 0 (null: every
  /// contact). A distributed run's rank adds those it decides.
  void add_ledger_terms(const Lattice& lat, const double* u, const double* v,
                        const std::vector<std::uint8_t>* counted, ExactSum& energy,
                        ExactSum& work) const;
  /// Contact energy of the last add_forces [J].
  double energy() const { return energy_; }
  int size() const { return static_cast<int>(springs_.size()); }
  int active() const { return active_; }
  /// Contact length of the k-th spring handed to add() [m].
  double contact_length(int k) const { return length_[k]; }
  /// The broken springs' contacts as a checkpoint holds them (records "contact.*").
  void save_state(StateWriter& out) const;
  void restore_state(const StateReader& in);

 private:
  std::vector<int> springs_;
  std::vector<double> k_n_, length_;
  std::vector<double> fx_, fy_;  // force on node j of each broken spring, last add_forces
  double energy_ = 0;
  int active_ = 0;
};

}  // namespace lsma
