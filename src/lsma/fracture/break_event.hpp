// One spring breaking (docs/model.md §6): what the break pass records and the broken-spring log
// (CSV) and the crack analytics read.
#pragma once

#include <cstdint>

namespace lsma {

/// Which strain measure passed the spring's critical strain.
enum class BreakMode : std::uint8_t {
  normal,     // normal strain (l - L0) / L0 of the current chord
  principal,  // largest principal value of (normal strain, shear strain)
  released,   // lost both of its triangles to breaks of neighbouring springs
};

struct BreakEvent {
  double time = 0;       // [s]
  long step = 0;         // integration step in which the spring broke
  int spring = -1;       // spring id (Lattice::springs)
  double x = 0, y = 0;   // reference midpoint of the spring [m]
  double strain = 0;     // the measure that passed the threshold
  double threshold = 0;  // the spring's critical strain
  BreakMode mode = BreakMode::normal;
};

inline const char* to_string(BreakMode m) {
  return m == BreakMode::normal ? "normal" : m == BreakMode::principal ? "principal" : "released";
}

}  // namespace lsma
