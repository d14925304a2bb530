// Per-spring strains and forces of a small-displacement state, in the spring's own frame
// (n along i->j, s = z x n). Used for output and, later, the breaking criteria.
#pragma once

#include <vector>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

struct SpringMeasures {
  // normal strain (d_j - d_i).n / L0; shear strain (d_j - d_i).s / L0 - (phi_i + phi_j)/2,
  // the chord's rotation relative to the mean rotation of its ends (0 under a rigid rotation
  // in the linear theory; for cst phi = 0).
  std::vector<double> normal_strain, shear_strain;
  // Force and moment the spring exerts on node i, in the spring frame [N, N, N m].
  std::vector<double> normal_force, shear_force, moment_i;
};

SpringMeasures spring_measures(const Lattice& lat, const double* u, const double* v,
                               const double* phi);

}  // namespace lsma
