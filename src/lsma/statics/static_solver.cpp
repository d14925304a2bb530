#include "lsma/statics/static_solver.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "lsma/core/error.hpp"
#include "lsma/forces/stiffness_entries.hpp"

namespace lsma {

// The zero-energy modes of an intact, connected lattice: translations, the rigid rotation
// about the centroid (with phi = theta) and, for Allman, the uniform-phi mode (OPT gives it
// energy). Returns the names of the modes that no support restrains, as a sentence.
std::string free_modes(const Lattice& lat, const std::vector<char>& is_prescribed, int nd,
                       const std::vector<int>* nodes) {
  const int n = nodes ? static_cast<int>(nodes->size()) : lat.n_nodes();
  auto node = [&](int k) { return nodes ? (*nodes)[k] : k; };
  const int n_modes = nd == 3 && !lat.node_frame_forces ? 4 : 3;
  double cx = 0, cy = 0;
  for (int k = 0; k < n; ++k) {
    cx += lat.nodes.x0[node(k)] / n;
    cy += lat.nodes.y0[node(k)] / n;
  }
  std::vector<Eigen::VectorXd> rows;  // each row: mode values at one prescribed DOF
  for (int q = 0; q < n; ++q)
    for (int k = 0; k < nd; ++k) {
      const int a = node(q);
      if (!is_prescribed[nd * a + k]) continue;
      Eigen::VectorXd r = Eigen::VectorXd::Zero(n_modes);
      const double X = lat.nodes.x0[a] - cx, Y = lat.nodes.y0[a] - cy;
      if (k == 0) r(0) = 1.0, r(2) = -Y;
      if (k == 1) r(1) = 1.0, r(2) = X;
      if (k == 2) r(2) = 1.0;
      if (k == 2 && n_modes == 4) r(3) = 1.0;
      rows.push_back(r);
    }
  Eigen::MatrixXd R(rows.size(), n_modes);
  for (std::size_t r = 0; r < rows.size(); ++r) R.row(r) = rows[r].transpose();
  // Null space of R: the combinations of modes that every support leaves untouched.
  Eigen::MatrixXd gram =
      rows.empty() ? Eigen::MatrixXd::Zero(n_modes, n_modes) : Eigen::MatrixXd(R.transpose() * R);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(gram);
  const double tol = 1e-10 * std::max(1.0, es.eigenvalues().cwiseAbs().maxCoeff());
  std::string out;
  const char* names[4] = {"translation in x", "translation in y", "rigid rotation",
                          "equal-rotation mode (phi = const, u = v = 0)"};
  for (int m = 0; m < n_modes; ++m) {
    if (es.eigenvalues()(m) > tol) continue;
    Eigen::VectorXd mode = es.eigenvectors().col(m);
    // Name the mode by its dominant component in the basis {tx, ty, rot(phi=theta), phi}.
    int big = 0;
    mode.cwiseAbs().maxCoeff(&big);
    if (!out.empty()) out += "; ";
    out += names[big];
  }
  return out;
}

namespace {

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor>;

// a + b = s + e exactly (Knuth's TwoSum, round-to-nearest).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// hi + lo += dx, renormalized so that hi is the double nearest to the sum.
inline void add_double_double(double& hi, double& lo, double dx) {
  double s, e;
  two_sum(hi, dx, s, e);
  e += lo;
  hi = s + e;
  lo = e - (hi - s);
}

// r_i = f_i - sum_j K_ij (hi_j + lo_j) over the free rows i of K and all N columns j (so the
// prescribed values enter). Each product K_ij hi_j is split exactly by an FMA into p + pe and
// the row sum is carried as s + e by TwoSum: the cancellation between terms of size
// |K_ij| |d_j| ~ 1e8 |r_i| costs no digits. The small parts (pe, e, K_ij lo_j) are summed in
// double, their own error is ~eps^2 |K| |d|. Returns r rounded to double (length n_free).
Eigen::VectorXd residual(const RowSparse& Kf, const Eigen::VectorXd& f, const Eigen::VectorXd& hi,
                         const Eigen::VectorXd& lo) {
  Eigen::VectorXd r(Kf.rows());
  for (int i = 0; i < Kf.rows(); ++i) {
    double sum = f[i], small = 0;
    for (RowSparse::InnerIterator it(Kf, i); it; ++it) {
      const double a = it.value(), b = hi[it.col()];
      const double p = -a * b, pe = std::fma(-a, b, -p);  // -a b = p + pe exactly
      double e;
      two_sum(sum, p, sum, e);
      small += e + pe - a * lo[it.col()];
    }
    r[i] = sum + small;
  }
  return r;
}

}  // namespace

void check_supports(const Lattice& lat, const std::vector<PrescribedDof>& prescribed) {
  const int nd = lat.dofs_per_node;
  std::vector<char> is_prescribed(nd * static_cast<std::size_t>(lat.n_nodes()), 0);
  for (const auto& p : prescribed)
    if (p.dof < nd) is_prescribed[nd * p.node + p.dof] = 1;  // phi is no DOF of cst
  if (const std::string modes = free_modes(lat, is_prescribed, nd); !modes.empty()) {
    std::string hint;
    if (modes.find("equal-rotation") != std::string::npos)
      hint =
          " For the lsma (Allman) model an unsupported phi leaves the equal-rotation mode "
          "free: hold phi on at least one node (e.g. fix = [\"u\", \"v\", \"phi\"] on the clamp).";
    throw SolveError("singular stiffness: the supports leave free the " + modes + "." + hint);
  }
}

namespace {

// The node arrays u, v, phi of a DOF vector with nd DOFs per node (phi = 0 when nd = 2).
void store_field(const Eigen::VectorXd& d, int nd, StaticSolution& sol) {
  const int n = static_cast<int>(d.size()) / nd;
  sol.u.assign(n, 0.0);
  sol.v.assign(n, 0.0);
  sol.phi.assign(n, 0.0);
  for (int a = 0; a < n; ++a) {
    sol.u[a] = d[nd * a];
    sol.v[a] = d[nd * a + 1];
    if (nd == 3) sol.phi[a] = d[nd * a + 2];
  }
}

}  // namespace

StaticSystem static_system(const Lattice& lat, const BoundaryConditions& bc) {
  const int n = lat.n_nodes();
  const int nd = lat.dofs_per_node;
  const int N = nd * n;
  check_supports(lat, bc.prescribed);
  StaticSystem sys;
  sys.nd = nd;
  std::vector<char> is_prescribed(N, 0);
  sys.prescribed = Eigen::VectorXd::Zero(N);
  for (const auto& p : bc.prescribed) {
    if (p.dof >= nd) continue;  // phi is no DOF of cst
    is_prescribed[nd * p.node + p.dof] = 1;
    sys.prescribed[nd * p.node + p.dof] = p.value;
  }
  std::vector<int>& free_index = sys.free_index;
  free_index.assign(N, -1);
  for (int g = 0; g < N; ++g)
    if (!is_prescribed[g]) {
      free_index[g] = sys.n_free++;
      sys.free_dof.push_back(g);
    }
  const int n_free = sys.n_free;
  if (n_free == 0) return sys;

  sys.f = Eigen::VectorXd::Zero(n_free);
  for (int a = 0; a < n; ++a) {
    const double fa[3] = {bc.fx[a], bc.fy[a], bc.moment[a]};
    for (int k = 0; k < nd; ++k)
      if (free_index[nd * a + k] >= 0) sys.f[free_index[nd * a + k]] += fa[k];
  }
  // The free rows of K over all columns (for the residual), and K_ff made of the same entries.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * static_cast<std::size_t>(lat.n_springs()));
  for_each_stiffness_entry(lat, nd, [&](int a, int p, int b, int q, double v) {
    const int r = nd * a + p;
    if (free_index[r] >= 0) trip.emplace_back(free_index[r], nd * b + q, v);
  });
  RowSparse& Kf = sys.Kf;
  Kf.resize(n_free, N);
  Kf.setFromTriplets(trip.begin(), trip.end());
  trip = {};
  RowSparse Kff_rows(n_free, n_free);  // free_index is increasing: rows stay sorted
  Kff_rows.reserve(Kf.nonZeros());
  for (int r = 0; r < n_free; ++r) {
    Kff_rows.startVec(r);
    for (RowSparse::InnerIterator it(Kf, r); it; ++it)
      if (free_index[it.col()] >= 0) Kff_rows.insertBack(r, free_index[it.col()]) = it.value();
  }
  Kff_rows.finalize();
  sys.Kff = Kff_rows;  // column storage for the factorization
  return sys;
}

StaticSolution refine_static_solution(const StaticSystem& sys, const ReducedSolve& solve,
                                      const StaticSolveOptions& options) {
  const int nd = sys.nd;
  const int N = static_cast<int>(sys.free_index.size());
  const int n_free = sys.n_free;
  const std::vector<int>& free_index = sys.free_index;
  Eigen::VectorXd hi = sys.prescribed, lo = Eigen::VectorXd::Zero(N);  // d = hi + lo
  StaticSolution sol;
  if (n_free == 0) {  // everything prescribed: nothing to solve, the field is the answer
    store_field(hi, nd, sol);
    return sol;
  }
  const RowSparse& Kf = sys.Kf;
  const Eigen::VectorXd& f = sys.f;
  // r_f = f_f - K_fp d_p: the residual at d_f = 0, formed as accurately as every later one.
  const Eigen::VectorXd rhs = residual(Kf, f, hi, lo);
  const double rn = rhs.norm();
  auto relative = [rn](const Eigen::VectorXd& r) { return rn > 0 ? r.norm() / rn : r.norm(); };

  sol.n_free = n_free;
  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::VectorXd x0 = solve(rhs);
  for (int g = 0; g < N; ++g)
    if (free_index[g] >= 0) hi[g] = x0[free_index[g]];
  Eigen::VectorXd res = residual(Kf, f, hi, lo);
  double rho = relative(res);
  sol.unrefined_relative_residual = rho;
  // Refinement: d += K_ff^-1 r with the inner solver at hand. Each step shrinks the residual by
  // the inner solve's own accuracy (for the LDLT factors 1e-8 on the Gmsh cantilever, 2e-6 at
  // 1600 x 16 cells), so two or three steps reach the double-double floor.
  const double eps = std::numeric_limits<double>::epsilon();
  bool settled = false;  // the last correction moved the doubles by less than their round-off
  while (sol.refinement_steps < options.max_refinement_steps &&
         !(rho <= options.target_residual && settled)) {
    const Eigen::VectorXd dx = solve(res);
    Eigen::VectorXd hi1 = hi, lo1 = lo;
    double dx_max = 0, x_max = 0;
    for (int g = 0; g < N; ++g) {
      if (free_index[g] < 0) continue;
      add_double_double(hi1[g], lo1[g], dx[free_index[g]]);
      dx_max = std::max(dx_max, std::abs(dx[free_index[g]]));
      x_max = std::max(x_max, std::abs(hi1[g]));
    }
    Eigen::VectorXd res1 = residual(Kf, f, hi1, lo1);
    const double rho1 = relative(res1);
    if (!(rho1 < rho)) break;  // no progress (or NaN): keep the better iterate
    hi.swap(hi1);
    lo.swap(lo1);
    res.swap(res1);
    rho = rho1;
    ++sol.refinement_steps;
    settled = dx_max <= eps * x_max;
  }
  sol.relative_residual = rho;
  sol.rounded_relative_residual = relative(residual(Kf, f, hi, Eigen::VectorXd::Zero(N)));
  double x_norm2 = 0;
  for (int g = 0; g < N; ++g)
    if (free_index[g] >= 0) x_norm2 += hi[g] * hi[g];
  // The normwise backward error: tiny when the residual is small next to |K| |d|.
  sol.backward_error = res.norm() / (sys.Kff.norm() * std::sqrt(x_norm2) + rn);
  sol.refinement_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  if (!(rho <= options.fail_residual)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the static solve did not converge: relative residual %.3e after %d refinement "
                  "steps (limit %.1e); ",
                  rho, sol.refinement_steps, options.fail_residual);
    throw SolveError(std::string(buf) +
                     "the stiffness is numerically singular (condition number near 1/eps): is "
                     "some part of the lattice held only by springs many orders of magnitude "
                     "softer than the rest?");
  }
  store_field(hi, nd, sol);
  return sol;
}

StaticSolution solve_static(const Lattice& lat, const BoundaryConditions& bc,
                            const StaticSolveOptions& options) {
  const StaticSystem sys = static_system(lat, bc);
  if (sys.n_free == 0) return refine_static_solution(sys, {}, options);
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(sys.Kff);
  const double factor_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (ldlt.info() != Eigen::Success)
    throw SolveError(
        "singular stiffness: the factorization failed (is every part of the "
        "lattice connected to a support?)");
  // A zero-energy mode that the support check cannot see (e.g. a part of the mesh that is
  // connected to nothing) shows as a pivot at round-off level.
  const Eigen::VectorXd piv = ldlt.vectorD();
  const double pmax = piv.cwiseAbs().maxCoeff();
  if (piv.minCoeff() < -1e-13 * pmax)
    throw SolveError(
        "the stiffness is not positive definite: a pivot is negative (" +
        std::to_string(piv.minCoeff() / pmax) +
        " of the largest); some springs have negative stiffness (the born model's shear "
        "springs read off the cst mapping can)");
  if (piv.minCoeff() <= 1e-13 * pmax)
    throw SolveError("singular stiffness: a pivot vanished (" +
                     std::to_string(piv.minCoeff() / pmax) +
                     " of the largest); is every part of the lattice connected to a support?");
  StaticSolution sol = refine_static_solution(
      sys, [&ldlt](const Eigen::VectorXd& r) -> Eigen::VectorXd { return ldlt.solve(r); }, options);
  sol.factor_seconds = factor_seconds;
  return sol;
}

}  // namespace lsma
