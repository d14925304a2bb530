#include "lsma/parallel/petsc_static_solve.hpp"

#include <petscksp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/parallel/partition.hpp"

namespace lsma {

namespace {

// A PETSc call's error code as an InternalError with PETSc's message (PETSc prints nothing:
// its error handler returns the code, PetscScope).
void ok(PetscErrorCode code, const char* what) {
  if (code == 0) return;
  const char* text = nullptr;
  PetscErrorMessage(code, &text, nullptr);
  throw InternalError(std::string("PETSc: ") + what +
                      " failed: " + (text ? text : "error " + std::to_string(code)));
}

// PETSc from here to the end of the scope, on MPI's world communicator (MPI is initialised).
class PetscScope {
 public:
  PetscScope() {
    // No signal handler of PETSc's: a crash reaches the program's (and the sanitizers').
    static char name[] = "lsma", no_signals[] = "-no_signal_handler";
    static char* args[] = {name, no_signals, nullptr};
    int argc = 2;
    char** argv = args;
    ok(PetscInitialize(&argc, &argv, nullptr, nullptr), "PetscInitialize");
    ok(PetscPushErrorHandler(PetscReturnErrorHandler, nullptr), "PetscPushErrorHandler");
  }
  ~PetscScope() {
    PetscPopErrorHandler();
    PetscFinalize();
  }
  PetscScope(const PetscScope&) = delete;
  PetscScope& operator=(const PetscScope&) = delete;
};

// Owners of PETSc objects, destroyed before the scope ends.
struct MatOwner {
  Mat m = nullptr;
  ~MatOwner() { MatDestroy(&m); }
};
struct VecOwner {
  Vec v = nullptr;
  ~VecOwner() { VecDestroy(&v); }
};
struct KspOwner {
  KSP k = nullptr;
  ~KspOwner() { KSPDestroy(&k); }
};
struct ScatterOwner {
  VecScatter s = nullptr;
  ~ScatterOwner() { VecScatterDestroy(&s); }
};
struct NullSpaceOwner {
  MatNullSpace s = nullptr;
  ~NullSpaceOwner() { MatNullSpaceDestroy(&s); }
};

// PETSc's numbering of the nd n DOFs: rank q's owned points (increasing id) get the rows
// first[q] ... first[q + 1) - 1, nd per point, in the order of the ranks.
struct Numbering {
  std::vector<int> of_dof;  // length N: a DOF's PETSc row
  std::vector<int> dof_of;  // length N: the DOF of a PETSc row
  std::vector<int> first;   // length ranks + 1
  std::vector<int> owned;   // this rank's points, increasing
};

Numbering numbering(const std::vector<int>& part, int ranks, int rank, int nd) {
  const int n = static_cast<int>(part.size());
  Numbering num;
  std::vector<int> count(ranks, 0);
  for (int a = 0; a < n; ++a) ++count[part[a]];
  num.first.assign(ranks + 1, 0);
  for (int q = 0; q < ranks; ++q) num.first[q + 1] = num.first[q] + nd * count[q];
  std::vector<int> next(num.first.begin(), num.first.end() - 1);
  num.of_dof.assign(static_cast<std::size_t>(nd) * n, -1);
  num.dof_of.assign(static_cast<std::size_t>(nd) * n, -1);
  for (int a = 0; a < n; ++a) {
    const int q = part[a];
    for (int k = 0; k < nd; ++k) {
      const int row = next[q]++;
      num.of_dof[nd * a + k] = row;
      num.dof_of[row] = nd * a + k;
    }
    if (q == rank) num.owned.push_back(a);
  }
  return num;
}

}  // namespace

StaticSolution solve_static_petsc(const Lattice& lat, const BoundaryConditions& bc,
                                  const PetscStaticOptions& options) {
  const auto t_setup = std::chrono::steady_clock::now();
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  const int n = lat.n_nodes();
  const StaticSystem sys = static_system(lat, bc);  // every rank alike
  DistributedSolveFigures figures;
  figures.ranks = ranks;
  figures.solver = to_string(options.solver);
  if (sys.n_free == 0) {
    StaticSolution sol = refine_static_solution(sys, {}, options.refinement);
    sol.distributed = figures;
    return sol;
  }
  const int nd = sys.nd;
  const int N = nd * n;

  // The partition (the same on every rank) and PETSc's numbering.
  const auto& sp = lat.springs;
  const Numbering num =
      numbering(partition_points(point_graph(n, sp.i, sp.j), ranks), ranks, rank, nd);
  const int row0 = num.first[rank], row1 = num.first[rank + 1];
  const int n_local = row1 - row0;

  // The symmetric diagonal scaling A = S K S, S = diag(K_ff)^(-1/2) over the free DOFs (a
  // prescribed DOF's row is then 1 on the diagonal): the u, v rows (~E t) and the phi rows
  // (~E t l^2) become alike, which GAMG's aggregation needs (on a 200 x 50 lsma plate it took
  // the iterations from 484 to ~150 in three solves). x = S y, b = S r; the near-null modes
  // z of K are S^-1 z for A.
  std::vector<double> scale(sys.n_free);
  for (int r = 0; r < sys.n_free; ++r) {
    const double d = sys.Kff.coeff(r, r);
    if (!(d > 0))
      throw SolveError(
          "the stiffness is not positive definite: a diagonal entry is not positive; some "
          "springs have negative stiffness, or a DOF has none");
    scale[r] = 1.0 / std::sqrt(d);
  }

  PetscScope petsc;
  MatOwner A;
  VecOwner b, x, all;
  KspOwner ksp;
  ScatterOwner to_all;
  NullSpaceOwner near_null;

  // This rank's rows: their columns (PETSc's numbering) and values; the preallocation counts
  // those of the rank's own block (diagonal) and the others (off-diagonal).
  std::vector<PetscInt> d_nnz(n_local, 0), o_nnz(n_local, 0);
  std::vector<std::vector<PetscInt>> cols(n_local);
  std::vector<std::vector<PetscScalar>> vals(n_local);
  for (int row = row0; row < row1; ++row) {
    const int g = num.dof_of[row], r = sys.free_index[g], l = row - row0;
    if (r < 0) {
      cols[l].push_back(row);
      vals[l].push_back(1.0);
    } else {
      // K_ff is symmetric: its column r holds row r.
      for (Eigen::SparseMatrix<double>::InnerIterator it(sys.Kff, r); it; ++it) {
        cols[l].push_back(num.of_dof[sys.free_dof[it.row()]]);
        vals[l].push_back(scale[r] * it.value() * scale[it.row()]);
      }
    }
    for (PetscInt c : cols[l]) ++(c >= row0 && c < row1 ? d_nnz[l] : o_nnz[l]);
  }
  ok(MatCreate(PETSC_COMM_WORLD, &A.m), "MatCreate");
  ok(MatSetSizes(A.m, n_local, n_local, N, N), "MatSetSizes");
  ok(MatSetType(A.m, MATAIJ), "MatSetType");
  ok(MatSetBlockSize(A.m, nd), "MatSetBlockSize");
  ok(MatMPIAIJSetPreallocation(A.m, 0, d_nnz.data(), 0, o_nnz.data()), "preallocation");
  ok(MatSeqAIJSetPreallocation(A.m, 0, d_nnz.data()), "preallocation");
  ok(MatSetOption(A.m, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE), "MatSetOption");
  for (int l = 0; l < n_local; ++l) {
    const PetscInt row = row0 + l;
    ok(MatSetValues(A.m, 1, &row, static_cast<PetscInt>(cols[l].size()), cols[l].data(),
                    vals[l].data(), INSERT_VALUES),
       "MatSetValues");
  }
  cols = {};
  vals = {};
  ok(MatAssemblyBegin(A.m, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  ok(MatAssemblyEnd(A.m, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  ok(MatSetOption(A.m, MAT_SYMMETRIC, PETSC_TRUE), "MatSetOption");
  ok(MatSetOption(A.m, MAT_SPD, PETSC_TRUE), "MatSetOption");
  ok(MatCreateVecs(A.m, &x.v, &b.v), "MatCreateVecs");
  ok(VecScatterCreateToAll(x.v, &to_all.s, &all.v), "VecScatterCreateToAll");

  ok(KSPCreate(PETSC_COMM_WORLD, &ksp.k), "KSPCreate");
  ok(KSPSetOperators(ksp.k, A.m, A.m), "KSPSetOperators");
  PC pc = nullptr;
  ok(KSPGetPC(ksp.k, &pc), "KSPGetPC");
  if (options.solver == DistributedSolver::direct) {
    ok(KSPSetType(ksp.k, KSPPREONLY), "KSPSetType");
    ok(PCSetType(pc, PCLU), "PCSetType");
    ok(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
    figures.method = "MUMPS sparse LU (PETSc KSPPREONLY, PCLU, MATSOLVERMUMPS)";
  } else {
    ok(KSPSetType(ksp.k, KSPCG), "KSPSetType");
    ok(KSPSetNormType(ksp.k, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
    ok(KSPSetTolerances(ksp.k, options.krylov_rtol, 0.0, PETSC_DEFAULT,
                        options.krylov_max_iterations),
       "KSPSetTolerances");
    ok(PCSetType(pc, PCGAMG), "PCSetType");
    figures.method = "conjugate gradients with smoothed-aggregation AMG (PETSc KSPCG, PCGAMG)";
    if (options.near_null_space) {
      // The rigid-body modes over all DOFs (the rows of this rank), orthonormalized.
      const int n_modes = nd == 3 && !lat.node_frame_forces ? 4 : 3;
      double cx = 0, cy = 0;
      for (int a = 0; a < n; ++a) {
        cx += lat.nodes.x0[a] / n;
        cy += lat.nodes.y0[a] / n;
      }
      std::vector<VecOwner> modes(n_modes);
      std::vector<Vec> vecs(n_modes);
      for (int m = 0; m < n_modes; ++m) {
        ok(VecDuplicate(x.v, &modes[m].v), "VecDuplicate");
        PetscScalar* v = nullptr;
        ok(VecGetArray(modes[m].v, &v), "VecGetArray");
        for (int l = 0; l < n_local; ++l) {
          const int g = num.dof_of[row0 + l], a = g / nd, k = g % nd;
          const double X = lat.nodes.x0[a] - cx, Y = lat.nodes.y0[a] - cy;
          double value = 0;
          if (m == 0) value = k == 0;
          if (m == 1) value = k == 1;
          if (m == 2) value = k == 0 ? -Y : k == 1 ? X : 1.0;
          if (m == 3) value = k == 2;
          const int f = sys.free_index[g];
          v[l] = f >= 0 ? value / scale[f] : value;
        }
        ok(VecRestoreArray(modes[m].v, &v), "VecRestoreArray");
        for (int q = 0; q < m; ++q) {  // modified Gram-Schmidt
          PetscScalar dot = 0;
          ok(VecDot(modes[m].v, vecs[q], &dot), "VecDot");
          ok(VecAXPY(modes[m].v, -dot, vecs[q]), "VecAXPY");
        }
        ok(VecNormalize(modes[m].v, nullptr), "VecNormalize");
        vecs[m] = modes[m].v;
      }
      ok(MatNullSpaceCreate(PETSC_COMM_WORLD, PETSC_FALSE, n_modes, vecs.data(), &near_null.s),
         "MatNullSpaceCreate");
      ok(MatSetNearNullSpace(A.m, near_null.s), "MatSetNearNullSpace");
      figures.method += ", near-null space: " + std::to_string(n_modes) + " rigid-body modes";
    }
  }
  ok(KSPSetOptionsPrefix(ksp.k, "lsma_"), "KSPSetOptionsPrefix");
  ok(KSPSetFromOptions(ksp.k), "KSPSetFromOptions");
  {
    const PetscErrorCode code = KSPSetUp(ksp.k);
    if (code != 0) {
      const char* text = nullptr;
      PetscErrorMessage(code, &text, nullptr);
      throw SolveError(std::string("the distributed static solve (") + figures.method +
                       ") could not set up: " + (text ? text : "PETSc error") +
                       "; is every part of the lattice connected to a support?");
    }
  }
  figures.setup_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();

  // One reduced solve: r (free DOFs, the one-process order) into b's rows of this rank, the
  // KSP, and x gathered to every rank back in the one-process order.
  const ReducedSolve solve = [&](const Eigen::VectorXd& r) -> Eigen::VectorXd {
    PetscScalar* bv = nullptr;
    ok(VecGetArray(b.v, &bv), "VecGetArray");
    for (int l = 0; l < n_local; ++l) {
      const int f = sys.free_index[num.dof_of[row0 + l]];
      bv[l] = f >= 0 ? scale[f] * r[f] : 0.0;
    }
    ok(VecRestoreArray(b.v, &bv), "VecRestoreArray");
    const PetscErrorCode code = KSPSolve(ksp.k, b.v, x.v);
    KSPConvergedReason reason = KSP_CONVERGED_ITERATING;
    KSPGetConvergedReason(ksp.k, &reason);
    if (code != 0 || reason < 0) {
      const char* text = nullptr;
      if (code != 0) PetscErrorMessage(code, &text, nullptr);
      throw SolveError(
          std::string("the distributed static solve (") + figures.method +
          ") failed: " + (code != 0 ? (text ? text : "PETSc error") : KSPConvergedReasons[reason]) +
          "; is every part of the lattice connected to a support?");
    }
    PetscInt its = 0;
    ok(KSPGetIterationNumber(ksp.k, &its), "KSPGetIterationNumber");
    // The true residual |b - A x| / |b|, in double (PREONLY keeps no norm of its own).
    VecOwner ax;
    ok(VecDuplicate(b.v, &ax.v), "VecDuplicate");
    ok(MatMult(A.m, x.v, ax.v), "MatMult");
    ok(VecAYPX(ax.v, -1.0, b.v), "VecAYPX");
    PetscReal rn = 0, bn = 0;
    ok(VecNorm(ax.v, NORM_2, &rn), "VecNorm");
    ok(VecNorm(b.v, NORM_2, &bn), "VecNorm");
    figures.iterations.push_back(static_cast<int>(its));
    figures.relative_residuals.push_back(bn > 0 ? rn / bn : rn);
    ok(VecScatterBegin(to_all.s, x.v, all.v, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin");
    ok(VecScatterEnd(to_all.s, x.v, all.v, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd");
    const PetscScalar* xv = nullptr;
    ok(VecGetArrayRead(all.v, &xv), "VecGetArrayRead");
    Eigen::VectorXd out(sys.n_free);
    for (int f = 0; f < sys.n_free; ++f) out[f] = scale[f] * xv[num.of_dof[sys.free_dof[f]]];
    ok(VecRestoreArrayRead(all.v, &xv), "VecRestoreArrayRead");
    return out;
  };
  StaticSolution sol = refine_static_solution(sys, solve, options.refinement);
  sol.factor_seconds = figures.setup_seconds;
  sol.distributed = std::move(figures);
  return sol;
}

}  // namespace lsma
