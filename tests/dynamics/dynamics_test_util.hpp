// Small lattices for the dynamics tests: the steel plates of tests/support/scenes.hpp (built
// from decks) and the clamp as prescribed motions.
#pragma once

#include "../support/scenes.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"

namespace lsma::test {

/// Clamps (u, v, phi = 0) on a node set, as prescribed motions.
inline std::vector<PrescribedMotion> clamp(const std::vector<int>& nodes) {
  std::vector<PrescribedMotion> m;
  for (int dof = 0; dof < 3; ++dof)
    m.push_back({PrescribedMotion::Kind::displacement, nodes, dof, 0.0, {}});
  return m;
}

}  // namespace lsma::test
