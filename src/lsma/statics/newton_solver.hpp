// Nonlinear static equilibrium of the lattice with objective (node-frame) spring forces and
// configuration-dependent loads: Newton's method on r(d) = f_int(d) + f_ext(d) = 0 over the
// free DOFs. The tangent -dr/dd is taken by the complex step, Im r(d + i h e) / h, exact to
// round-off (a slender lattice's tangent has a condition number of 1e10 and more, so a
// finite-difference tangent accurate to 1e-9 gives useless Newton directions), one complex
// evaluation per colour of a distance-2 colouring of the lattice graph and DOF (nodes of one
// colour share no neighbour, so their columns do not overlap), and factored by Eigen's
// SparseLU (the tangent is not symmetric). Costs O(colours x springs) per tangent.
#pragma once

#include <complex>
#include <functional>
#include <vector>

#include "lsma/bc/boundary_conditions.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// Adds the external forces at displacement (u, v) (complex: the solver differentiates them
/// by the complex step) to fx, fy, moment. Configuration-independent loads ignore u, v.
using Complex = std::complex<double>;
using ExternalForces = std::function<void(const Lattice&, const Complex* u, const Complex* v,
                                          Complex* fx, Complex* fy, Complex* moment)>;

/// Converged when |r|_free / |f_ext|_free < tolerance, or when the residual has reached its
/// round-off floor: it stopped falling (a Newton step gained less than a factor 2) while
/// below floor_tolerance. Slender lattices cancel large spring forces at every node, so the
/// attainable residual is ~1e-8 of the load rather than 1e-16; quadratic convergence
/// reaches that floor in a step or two, so stagnation there is convergence.
struct NewtonOptions {
  double tolerance = 1e-10;
  double floor_tolerance = 1e-6;
  int max_iterations = 30;
  NodeFrame frame = NodeFrame::chords;  // frames of the node-frame forces (models with phi)
  // If set, the forces are the element co-rotated ones of the lattice's triangle blocks
  // (lat.elements, mapping/element_blocks.hpp) instead.
  bool element_forces = false;
};

struct NewtonResult {
  bool converged = false;
  int iterations = 0;
  double relative_residual = 0;  // |r|_free / |f_ext|_free at the end
  double relative_step = 0;      // |last correction| / |d|
};

/// Greedy distance-2 colouring of the node graph (springs as edges); colour per node.
std::vector<int> distance2_colouring(const Lattice& lat, int* n_colours);

/// Solves from the lattice's current u, v, phi (prescribed DOFs set to their values).
/// Internal forces: node-frame for models with phi, global differences for cst.
NewtonResult solve_nonlinear_static(Lattice& lat, const std::vector<PrescribedDof>& prescribed,
                                    const ExternalForces& external, const NewtonOptions& options);

}  // namespace lsma
