// The energy ledger checks itself. At every output step of a dynamic run the ledger's terms
// (dynamics/explicit_dynamics.hpp, EnergyLedger) must obey seven invariants; each is measured
// against the run's energy scale W = max(largest |external work| so far, initial energy):
//   fracture_never_decreases   every increment of the fracture term >= -1e-9 W
//   softening_never_decreases  every increment of the softening term >= -1e-9 W
//   elastic_never_negative     elastic energy >= -1e-12 W
//   kinetic_within_work        kinetic energy <= external work + initial energy + 1e-9 W
//   balance_within_1_percent   |balance| <= 0.01 W
//   friction_never_decreases   every increment of the rigid walls' friction term >= -1e-9 W
//   contact_energy_never_negative  the walls' contact and ground-spring energies >= -1e-12 W
// (kinetic counts the free rigid walls' too). All but the balance hold exactly in exact
// arithmetic (the limits leave room for round-off only); the balance bounds the integrator's
// O(dt^2) energy error and, for the node-frame forces, which derive from no potential, their
// second-order departure from the triangles' energy (docs/fracture.md §3). A balance that closes
// because one term absorbs the error of another fails one of the others: that is why they are
// checked apart.
#pragma once

#include <string>
#include <vector>

#include "lsma/dynamics/explicit_dynamics.hpp"

namespace lsma {

struct LedgerInvariant {
  std::string name, rule;
  double limit = 0;                  // as a fraction of the energy scale W
  double worst = 0;                  // the largest excess found, as a fraction of W
  double worst_time = 0;             // [s]
  long violations = 0;               // output steps at which the rule failed
  double first_violation_time = -1;  // [s]; -1: never
  double first_violation_value = 0;  // the excess then, as a fraction of W
};

class LedgerCheck {
 public:
  LedgerCheck();
  /// Checks one output step (call in time order, the first at t = 0).
  void observe(const EnergyLedger& e);
  bool ok() const;
  long rows() const { return rows_; }
  /// The energy scale W of the last step [J].
  double scale() const { return scale_; }
  const std::vector<LedgerInvariant>& invariants() const { return inv_; }
  /// One line per violated invariant ("" when all hold).
  std::string violations_text() const;
  /// The checks' state as a checkpoint holds it (records "ledger_check.*").
  void save_state(StateWriter& out) const;
  void restore_state(const StateReader& in);

 private:
  std::vector<LedgerInvariant> inv_;
  long rows_ = 0;
  double scale_ = 0, max_work_ = 0, last_fracture_ = 0, last_softening_ = 0, last_friction_ = 0;
};

}  // namespace lsma
