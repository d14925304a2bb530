// Load stepping for the nonlinear static solver: Newton from the equilibrium at one load
// factor to the next, with the step halved where Newton fails (large rotations of slender
// bodies need it). Shared by `lsma run` (analysis type "nonlinear") and the follower study.
#pragma once

#include <functional>
#include <vector>

#include "lsma/statics/newton_solver.hpp"

namespace lsma {

/// The external forces at load factor lambda.
using LoadsAtFactor = std::function<ExternalForces(double lambda)>;

struct LoadStepResult {
  NewtonResult last;   // the solve that reached the target factor
  int iterations = 0;  // Newton iterations over every attempt, failed ones included
  int cuts = 0;        // how many times a step was halved
};

/// From the lattice's equilibrium at load factor `from` to the one at `to`, with the
/// prescribed values scaled by the factor too (`prescribed` holds them at factor 1; zero
/// supports stay zero). Newton at `to`;
/// if it fails, the lattice is restored and Newton aims at the midpoint of the remaining
/// step, and so on; after each converged intermediate factor it aims at `to` again. Throws
/// SolveError (with the factor reached) once the step would fall below min_step.
LoadStepResult step_load_factor(Lattice& lat, const std::vector<PrescribedDof>& prescribed,
                                const LoadsAtFactor& loads_at, double from, double to,
                                const NewtonOptions& options, double min_step);

}  // namespace lsma
