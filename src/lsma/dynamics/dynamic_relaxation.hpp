// Dynamic relaxation: static equilibrium reached by pseudo-time stepping of the spring
// network, for problems where assembling and factoring a stiffness is not wanted (large
// lattices, nonlinear spring measures). Fictitious masses m_r = R_r dt^2 / (4 s^2), with
// R_r the Gershgorin row sum of DOF r, dt = 1 and s = 0.9, equalise every DOF's stability
// limit (Underwood's choice); the pseudo-dynamics are damped adaptively at the critical
// damping of the Rayleigh-quotient frequency of the current displacement. Iterates until |f_int +
// f_ext| over the free DOFs falls below tol times the load scale (|f_ext|, or |f_int| of the first
// iterate when only prescribed displacements load the body).
#pragma once

#include "lsma/bc/boundary_conditions.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

struct RelaxationResult {
  bool converged = false;
  long iterations = 0;
  double relative_residual = 0;  // |f_int + f_ext|_free / load scale at the end
};

/// Relaxes lat.nodes.u, v, phi (start: their current values; prescribed DOFs are set to their
/// values) under the supports and loads of bc.
RelaxationResult relax_to_equilibrium(Lattice& lat, const BoundaryConditions& bc,
                                      double tol = 1e-10, long max_iterations = 2'000'000);

}  // namespace lsma
