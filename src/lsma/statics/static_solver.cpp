#include "lsma/statics/static_solver.hpp"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "lsma/core/error.hpp"
#include "lsma/forces/stiffness_entries.hpp"

namespace lsma {

namespace {

// The zero-energy modes of an intact, connected lattice: translations, the rigid rotation
// about the centroid (with phi = theta) and, for Allman, the uniform-phi mode (OPT gives it
// energy). Returns the names of the modes that no support restrains, as a sentence.
std::string free_modes(const Lattice& lat, const std::vector<char>& is_prescribed, int nd) {
  const int n = lat.n_nodes();
  const int n_modes = nd == 3 && !lat.node_frame_forces ? 4 : 3;
  double cx = 0, cy = 0;
  for (int a = 0; a < n; ++a) {
    cx += lat.nodes.x0[a] / n;
    cy += lat.nodes.y0[a] / n;
  }
  std::vector<Eigen::VectorXd> rows;  // each row: mode values at one prescribed DOF
  for (int a = 0; a < n; ++a)
    for (int k = 0; k < nd; ++k) {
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

}  // namespace

Eigen::SparseMatrix<double> assemble_lattice_stiffness(const Lattice& lat) {
  const int nd = lat.dofs_per_node;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * static_cast<std::size_t>(lat.n_springs()));
  for_each_stiffness_entry(lat, nd, [&](int a, int p, int b, int q, double k) {
    trip.emplace_back(nd * a + p, nd * b + q, k);
  });
  Eigen::SparseMatrix<double> K(nd * lat.n_nodes(), nd * lat.n_nodes());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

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

StaticSolution solve_static(const Lattice& lat, const BoundaryConditions& bc) {
  const int n = lat.n_nodes();
  const int nd = lat.dofs_per_node;
  const int N = nd * n;
  check_supports(lat, bc.prescribed);
  std::vector<char> is_prescribed(N, 0);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(N);
  for (const auto& p : bc.prescribed) {
    if (p.dof >= nd) continue;  // phi is no DOF of cst
    is_prescribed[nd * p.node + p.dof] = 1;
    d[nd * p.node + p.dof] = p.value;
  }
  std::vector<int> free_index(N, -1);
  int n_free = 0;
  for (int g = 0; g < N; ++g)
    if (!is_prescribed[g]) free_index[g] = n_free++;

  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_free);
  for (int a = 0; a < n; ++a) {
    const double f[3] = {bc.fx[a], bc.fy[a], bc.moment[a]};
    for (int k = 0; k < nd; ++k)
      if (free_index[nd * a + k] >= 0) rhs[free_index[nd * a + k]] += f[k];
  }
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * static_cast<std::size_t>(lat.n_springs()));
  for_each_stiffness_entry(lat, nd, [&](int a, int p, int b, int q, double v) {
    const int r = nd * a + p, c = nd * b + q;
    const int fr = free_index[r];
    if (fr < 0) return;
    const int fc = free_index[c];
    if (fc >= 0)
      trip.emplace_back(fr, fc, v);
    else
      rhs[fr] -= v * d[c];  // move the prescribed value to the right-hand side
  });
  Eigen::SparseMatrix<double> Kff(n_free, n_free);
  Kff.setFromTriplets(trip.begin(), trip.end());

  StaticSolution sol;
  sol.n_free = n_free;
  const auto t0 = std::chrono::steady_clock::now();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(Kff);
  sol.factor_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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
  const Eigen::VectorXd x = ldlt.solve(rhs);
  const double rn = rhs.norm(), res = (Kff * x - rhs).norm();
  sol.relative_residual = rn > 0 ? res / rn : res;
  // The residual of a slender lattice is dominated by cancellation in K x (entries ~E t,
  // forces ~F): the normwise backward error is the figure that shows a sound solve.
  sol.backward_error = res / (Kff.norm() * x.norm() + rn);
  for (int g = 0; g < N; ++g)
    if (free_index[g] >= 0) d[g] = x[free_index[g]];
  sol.u.assign(n, 0.0);
  sol.v.assign(n, 0.0);
  sol.phi.assign(n, 0.0);
  for (int a = 0; a < n; ++a) {
    sol.u[a] = d[nd * a];
    sol.v[a] = d[nd * a + 1];
    if (nd == 3) sol.phi[a] = d[nd * a + 2];
  }
  return sol;
}

}  // namespace lsma
