// `lsma crack DIR`: the causal crack-tip tracker (fracture/crack_tracker.hpp) on the output
// folder of a fracture run. The lattice is rebuilt from the run's deck (summary.json
// `deck_file`), the broken springs are read from DIR/breaks.csv, and DIR/crack.json is written
// (keys: docs/fracture.md, "Crack-tip tracking").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "lsma/fracture/break_event.hpp"
#include "lsma/fracture/crack_tracker.hpp"

namespace lsma {

struct Problem;

struct CrackReport {
  CrackTrack track;
  nlohmann::json json;  // what DIR/crack.json holds
};

/// Reads DIR (summary.json, the deck it names, breaks.csv), tracks the crack and writes
/// DIR/crack.json atomically. A NaN options.rayleigh_speed is taken from the material of the
/// first broken spring's triangle (of the lattice's first region without breaks). Throws
/// InputError for a missing folder or file, a malformed summary.json or breaks.csv (its
/// file:line:col), a deck whose lattice is not the run's (counts, or a row's midpoint that is
/// not its spring's), a material without a Rayleigh speed, or bad options.
CrackReport crack_report(const std::string& dir, TrackerOptions options);

/// What crack_report does once it has the run (and lsma.crack on a Simulation, from memory):
/// the Rayleigh speed as there, track_crack on p's mesh and lattice, and crack.json's content,
/// whose "run" block holds breaks, notch_tip and direction_given (crack_report adds dir and
/// deck_file). `deck_label` names the deck in the message of a material without density.
CrackReport crack_analysis(const Problem& p, const std::vector<BreakEvent>& events,
                           TrackerOptions options, const std::string& deck_label);

/// The Rayleigh wave speed of an isotropic material in plane stress or plane strain [m/s]:
/// the root xi = c_R / c_s in (0, 1) of (2 - xi^2)^2 = 4 sqrt(1 - xi^2 c_s^2 / c_p^2)
/// sqrt(1 - xi^2), with c_s^2 = E / (2 rho (1 + nu)) and c_p^2 = E / (rho (1 - nu^2)) (stress)
/// or E (1 - nu) / (rho (1 + nu) (1 - 2 nu)) (strain).
double rayleigh_speed(double E, double nu, double density, bool plane_strain);

}  // namespace lsma
