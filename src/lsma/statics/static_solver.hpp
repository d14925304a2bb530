// Linear static equilibrium of the spring network: K_lattice d = f with supports, solved by a
// sparse direct factorization (Eigen's SimplicialLDLT). K_lattice is assembled from the
// spring blocks, not from the elements: the static answer is the lattice's own.
#pragma once

#include <Eigen/Sparse>
#include <vector>

#include "lsma/bc/boundary_conditions.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

struct StaticSolution {
  std::vector<double> u, v, phi;   // length n
  double relative_residual = 0.0;  // |K_ff d_f - r_f| / |r_f| of the reduced system
  double backward_error = 0.0;     // |K_ff d_f - r_f| / (|K_ff| |d_f| + |r_f|), Frobenius/2-norms
  int n_free = 0;                  // unknowns solved for
  double factor_seconds = 0.0;
};

/// Lattice stiffness in the model's active DOFs (lat.dofs_per_node per node).
Eigen::SparseMatrix<double> assemble_lattice_stiffness(const Lattice& lat);

/// Throws SolveError naming the zero-energy modes of the intact lattice (translations, the
/// rigid rotation, Allman's equal-rotation mode) that the prescribed DOFs leave free.
void check_supports(const Lattice& lat, const std::vector<PrescribedDof>& prescribed);

/// Solves for the DOFs that are not prescribed. For "cst", phi is not a DOF: phi
/// prescriptions and moments are ignored and phi stays 0. Throws SolveError naming the
/// likely cause when the supports leave a zero-energy mode free (a rigid motion, or for
/// "lsma" Allman's equal-rotation mode when no phi is held) or the factorization is singular.
StaticSolution solve_static(const Lattice& lat, const BoundaryConditions& bc);

}  // namespace lsma
