#include "lsma/dynamics/ledger_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lsma {

namespace {
enum {
  fracture_rule,
  softening_rule,
  elastic_rule,
  kinetic_rule,
  balance_rule,
  friction_rule,
  contact_rule,
  n_rules
};
}

LedgerCheck::LedgerCheck() {
  inv_ = {
      {"fracture_never_decreases", "each increment of fracture_dissipation >= -limit * W", 1e-9},
      {"softening_never_decreases", "each increment of softening_dissipation >= -limit * W", 1e-9},
      {"elastic_never_negative", "elastic >= -limit * W", 1e-12},
      {"kinetic_within_work", "kinetic <= external_work + initial_total + limit * W", 1e-9},
      {"balance_within_1_percent", "|balance| <= limit * W", 1e-2},
      {"friction_never_decreases", "each increment of friction_dissipation >= -limit * W", 1e-9},
      {"contact_energy_never_negative",
       "contact_energy >= -limit * W and wall_spring >= -limit * W", 1e-12}};
}

void LedgerCheck::observe(const EnergyLedger& e) {
  max_work_ = std::max(max_work_, std::abs(e.external_work));
  scale_ = std::max(max_work_, std::abs(e.initial_total));
  const double kinetic = e.kinetic_translational + e.kinetic_rotational + e.wall_kinetic;
  // Each rule's excess over zero [J]: positive where the rule's quantity runs the wrong way.
  double excess[n_rules];
  excess[fracture_rule] = rows_ > 0 ? last_fracture_ - e.fracture_dissipation : 0.0;
  excess[softening_rule] = rows_ > 0 ? last_softening_ - e.softening_dissipation : 0.0;
  excess[elastic_rule] = -e.elastic;
  excess[kinetic_rule] = kinetic - e.external_work - e.initial_total;
  excess[balance_rule] = std::abs(e.balance());
  excess[friction_rule] = rows_ > 0 ? last_friction_ - e.friction_dissipation : 0.0;
  excess[contact_rule] = std::max(-e.contact_energy, -e.wall_spring);
  last_fracture_ = e.fracture_dissipation;
  last_friction_ = e.friction_dissipation;
  last_softening_ = e.softening_dissipation;
  ++rows_;
  for (int k = 0; k < n_rules; ++k) {
    LedgerInvariant& r = inv_[k];
    // A scale of zero (nothing has happened yet): any excess at all counts.
    const double frac = scale_ > 0 ? excess[k] / scale_ : (excess[k] > 0 ? HUGE_VAL : 0.0);
    if (frac > r.worst || rows_ == 1) {
      r.worst = std::max(frac, rows_ == 1 ? frac : r.worst);
      r.worst_time = e.time;
    }
    if (frac > r.limit) {
      if (r.violations++ == 0) {
        r.first_violation_time = e.time;
        r.first_violation_value = frac;
      }
    }
  }
}

bool LedgerCheck::ok() const {
  return std::all_of(inv_.begin(), inv_.end(),
                     [](const LedgerInvariant& r) { return r.violations == 0; });
}

std::string LedgerCheck::violations_text() const {
  std::string s;
  for (const auto& r : inv_) {
    if (r.violations == 0) continue;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "energy ledger: %s violated at %ld of %ld output steps (%s, limit %.0e), first "
                  "at t = %.6g s by %.3g W, worst %.3g W (W = %.6g J)\n",
                  r.name.c_str(), r.violations, rows_, r.rule.c_str(), r.limit,
                  r.first_violation_time, r.first_violation_value, r.worst, scale_);
    s += buf;
  }
  return s;
}

void LedgerCheck::save_state(StateWriter& out) const {
  std::vector<double> values;  // per invariant: worst, worst_time, first time, first value
  std::vector<long> violations;
  for (const LedgerInvariant& r : inv_) {
    values.insert(values.end(),
                  {r.worst, r.worst_time, r.first_violation_time, r.first_violation_value});
    violations.push_back(r.violations);
  }
  out.put("ledger_check.values", values);
  out.put("ledger_check.violations", violations);
  out.put("ledger_check.rows", rows_);
  out.put("ledger_check.sums",
          std::vector<double>{scale_, max_work_, last_fracture_, last_softening_, last_friction_});
}

void LedgerCheck::restore_state(const StateReader& in) {
  std::vector<double> values, sums;
  std::vector<long> violations;
  const long n = static_cast<long>(inv_.size());
  in.get("ledger_check.values", values, 4 * n);
  in.get("ledger_check.violations", violations, n);
  in.get("ledger_check.sums", sums, 5);
  for (std::size_t k = 0; k < inv_.size(); ++k) {
    LedgerInvariant& r = inv_[k];
    r.worst = values[4 * k];
    r.worst_time = values[4 * k + 1];
    r.first_violation_time = values[4 * k + 2];
    r.first_violation_value = values[4 * k + 3];
    r.violations = violations[k];
  }
  rows_ = in.get_long("ledger_check.rows");
  scale_ = sums[0];
  max_work_ = sums[1];
  last_fracture_ = sums[2];
  last_softening_ = sums[3];
  last_friction_ = sums[4];
}

}  // namespace lsma
