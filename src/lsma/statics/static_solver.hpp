// Linear static equilibrium of the spring network: K_lattice d = f with supports, solved by a
// sparse direct factorization (Eigen's SimplicialLDLT) followed by iterative refinement with
// the residual r_f - K_f d formed in double-double arithmetic and d carried as a
// double-double (hi + lo). K_lattice is assembled from the spring blocks, not from the
// elements: the static answer is the lattice's own.
//
// Why both: the entries of K (~E t) times d are ~1e8 times the loads on a slender beam, so a
// residual formed in double is round-off (plain refinement stalls at ~1e-7), and no vector of
// doubles has a residual below eps/2 || |K_f| |d| || / |r_f| (~3e-8 on the 2442-point Gmsh
// cantilever; ~1.5e-11 for 80-bit long double). The refined d = hi + lo reaches the target;
// u, v, phi hold hi, its correctly rounded value (docs/verification.md, "Static solve").
#pragma once

#include <Eigen/Sparse>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "lsma/bc/boundary_conditions.hpp"
#include "lsma/forces/stiffness_entries.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

struct StaticSolveOptions {
  double target_residual = 1e-12;  // refine until the relative residual is at most this ...
  int max_refinement_steps = 10;   // ... (and the doubles have settled), at most this often
  double fail_residual = 1e-6;     // SolveError if the refined residual stays above this
};

/// What a distributed solve (parallel/petsc_static_solve.hpp) adds to its solution's figures.
struct DistributedSolveFigures {
  int ranks = 1;
  std::string solver;           // the deck's analysis.distributed_solver: "cg_amg" or "direct"
  std::string method;           // the PETSc KSP and PC that ran, in words
  std::vector<int> iterations;  // the KSP's iterations, per reduced solve
  std::vector<double> relative_residuals;  // its |b - A x| / |b| in double, per reduced solve
  double setup_seconds = 0.0;              // the matrix, its near-null space, PCSetUp
};

struct StaticSolution {
  std::vector<double> u, v, phi;  // length n: the refined solution rounded to double (hi)
  // |r_f - K_ff d_f| / |r_f| of the reduced system (r_f = f_f - K_fp d_p), formed in
  // double-double, for the refined d_f = hi + lo.
  double relative_residual = 0.0;
  double unrefined_relative_residual = 0.0;  // the same for the LDLT solution before refinement
  double rounded_relative_residual = 0.0;    // the same for hi alone (u, v, phi as doubles)
  int refinement_steps = 0;                  // corrections applied after the LDLT solve
  double backward_error = 0.0;  // |r_f - K_ff d_f| / (|K_ff| |d_f| + |r_f|), Frobenius/2-norms
  int n_free = 0;               // unknowns solved for
  double factor_seconds = 0.0;
  double refinement_seconds = 0.0;
  std::optional<DistributedSolveFigures> distributed;  // solved by PETSc on several ranks
};

/// The reduced system K_ff d_f = r_f of a linear static solve, r_f = f_f - K_fp d_p: the
/// lattice stiffness assembled from the spring blocks (forces/stiffness_entries.hpp), the
/// prescribed DOFs taken out. A DOF is g = nd a + k (node a, k = u, v, phi); nd = 2 for cst,
/// whose phi is no DOF (its prescriptions and moments are ignored).
struct StaticSystem {
  using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  int nd = 0;                   // DOFs per node
  int n_free = 0;               // unknowns
  std::vector<int> free_index;  // length N = nd n: a DOF's row of K_ff, increasing; -1 prescribed
  std::vector<int> free_dof;    // length n_free: the DOF of each row of K_ff
  RowSparse Kf;                 // n_free x N: K's free rows over all columns (for residuals)
  Eigen::SparseMatrix<double> Kff;  // n_free x n_free, column storage; symmetric, so that its
                                    // column i is also its row i
  Eigen::VectorXd f;                // length n_free: the loads at the free DOFs
  Eigen::VectorXd prescribed;       // length N: the prescribed values, 0 at the free DOFs
};

/// The reduced system of the lattice under `bc`. Throws SolveError as check_supports does.
StaticSystem static_system(const Lattice& lat, const BoundaryConditions& bc);

/// One solve of the reduced system, x ~ K_ff^-1 r (length n_free): a factorization's, or
/// a Krylov method's to its tolerance. The inner solver of refine_static_solution.
using ReducedSolve = std::function<Eigen::VectorXd(const Eigen::VectorXd& r)>;

/// d_f = solve(r_f), then refined as solve_static says, with `solve` for every correction;
/// the residuals are formed in double-double. Fills every figure but the factor's
/// (factor_seconds, distributed); refinement_seconds counts from the first solve.
/// Deterministic: the same system and the same bits from `solve` give the same bits.
StaticSolution refine_static_solution(const StaticSystem& system, const ReducedSolve& solve,
                                      const StaticSolveOptions& options = {});

/// The zero-energy modes of a connected lattice (or of the connected piece made of `nodes`)
/// that the prescribed DOFs (is_prescribed: nd per node) leave free, named in a sentence;
/// empty if none: translations, the rigid rotation and, for lsma, Allman's equal-rotation mode.
std::string free_modes(const Lattice& lat, const std::vector<char>& is_prescribed, int nd,
                       const std::vector<int>* nodes = nullptr);

/// Throws SolveError naming the zero-energy modes of the intact lattice (translations, the
/// rigid rotation, Allman's equal-rotation mode) that the prescribed DOFs leave free.
void check_supports(const Lattice& lat, const std::vector<PrescribedDof>& prescribed);

/// Solves for the DOFs that are not prescribed. For "cst", phi is not a DOF: phi
/// prescriptions and moments are ignored and phi stays 0. Throws SolveError naming the
/// likely cause when the supports leave a zero-energy mode free (a rigid motion, or for
/// "lsma" Allman's equal-rotation mode when no phi is held) or the factorization is singular.
/// Refinement stops when the relative residual is at most options.target_residual and the
/// last correction was below round-off of the doubles (|dx|_inf <= eps |hi|_inf), when a
/// step does not lower the residual (that step is undone), or after max_refinement_steps.
/// A residual left above the target is reported, not hidden; above options.fail_residual
/// the factorization does not contract at all (cond(K_ff) eps ~ 1: numerically singular)
/// and the solve throws SolveError.
StaticSolution solve_static(const Lattice& lat, const BoundaryConditions& bc,
                            const StaticSolveOptions& options = {});

}  // namespace lsma
