// The linear static solve on several MPI ranks with PETSc (docs/parallel.md, "Static solves
// (PETSc)"): `mpirun -np N lsma run DECK` of a deck with [analysis] type = "static".
//
// Replicated setup: every rank holds the whole problem and forms the same reduced system
// K_ff d_f = r_f as one process (statics/static_solver.hpp, static_system). The METIS
// partition of the points (parallel/partition.hpp) gives each rank its owned points; PETSc's
// numbering puts each rank's owned points' DOFs in one contiguous block of rows (the ranks in
// order, each rank's points in increasing id, each point's nd DOFs u, v[, phi]), so that the
// matrix has PETSc block size nd. All nd n DOFs are rows: a prescribed DOF is a row and a
// column of its own, with 1 on the diagonal and a zero right-hand side, so its correction is
// 0. The matrix is K_ff scaled symmetrically by its diagonal, A = S K_ff S with
// S = diag(K_ff)^(-1/2): the u, v rows (~E t) and the phi rows (~E t l^2) alike, which the
// multigrid's aggregation needs. Each rank inserts its owned rows (MatMPIAIJ, preallocated per
// row: the columns owned by the rank and those of the others).
//
// The KSP (analysis.distributed_solver):
//   cg_amg: conjugate gradients (unpreconditioned residual norm) with PCGAMG, smoothed
//           aggregation, given the near-null space of the lattice: the translations (1, 0, 0),
//           (0, 1, 0), the rigid rotation (-(y - yc), x - xc, 1) about the centroid and, for the
//           lsma (Allman) element, the equal-rotation mode (0, 0, 1) (statics/static_solver.hpp,
//           free_modes), scaled by S^-1 and orthonormalized; relative tolerance 1e-10 of |b|
//           (b = S r: the scaled system's);
//   direct: MUMPS's sparse LU (PCLU, MATSOLVERMUMPS), one factorization, KSPPREONLY.
// Each reduced solve's answer is gathered to every rank in the one-process DOF order
// (VecScatterCreateToAll), and the unchanged refinement of the one-process solve
// (refine_static_solution: residuals in double-double) runs on every rank alike, with the
// PETSc solve as its inner solver. In double, no solver's residual goes below
// eps |K_ff| |d| / |r_f| (~1e-8 on the cantilevers): without refinement the answer would differ
// from one process's in the 8th digit; with it both are the double-double solution rounded.
// Every rank computes the same refinement from the same bits, so they agree on every decision
// (steps, SolveError) without communication, and each holds the solution.
//
// PETSc is initialised on MPI's world communicator (PETSc then leaves MPI_Finalize to the
// program: parallel/mpi_session.hpp) when the solve starts, and finalised when it returns.
// PETSC_OPTIONS (the environment) may add options with the prefix lsma_ (e.g.
// "-lsma_ksp_view", "-lsma_ksp_monitor"): a developer's knob, not a deck's.
#pragma once

#include "lsma/bc/boundary_conditions.hpp"
#include "lsma/core/vocabulary.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {

struct PetscStaticOptions {
  DistributedSolver solver = DistributedSolver::direct;
  double krylov_rtol = 1e-10;  // cg_amg: each reduced solve to |b - A x| <= rtol |b|
  int krylov_max_iterations = 20000;
  bool near_null_space = true;    // cg_amg: give GAMG the rigid-body modes
  StaticSolveOptions refinement;  // the outer refinement, as in one process
};

/// Collective over MPI_COMM_WORLD: every rank calls it with the same lattice and supports, and
/// every rank returns the same solution (its `distributed` figures filled in). Throws
/// SolveError (on every rank alike) as solve_static does, and when the KSP diverges.
StaticSolution solve_static_petsc(const Lattice& lat, const BoundaryConditions& bc,
                                  const PetscStaticOptions& options = {});

}  // namespace lsma
