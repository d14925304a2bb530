#include "lsma/statics/static_solver.hpp"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "lsma/core/error.hpp"

namespace lsma {

namespace {

// Emits the four blocks of spring s, keeping only the first nd DOFs per node, and for the
// node-frame form (opt) its terms in the phi columns of the diagonal blocks: the same
// linearization as the lattice's forces (lattice.hpp), so that the static answer is theirs.
template <class Emit>
void for_each_spring_entry(const Lattice& lat, int nd, Emit emit) {
  const auto& sp = lat.springs;
  const bool framed = linear_forces_in_node_frames(lat);
  for (int s = 0; s < sp.size(); ++s) {
    if (sp.state[s] != SpringState::intact) continue;
    const double* S = &sp.block[9 * static_cast<std::size_t>(s)];
    const int i = sp.i[s], j = sp.j[s];
    if (framed) {
      const NodeFramePhiColumns c = node_frame_phi_columns(lat, s);
      for (int p = 0; p < nd; ++p) {
        emit(nd * i + p, nd * i + 2, c.at_i[p]);
        emit(nd * j + p, nd * j + 2, c.at_j[p]);
      }
    }
    for (int p = 0; p < nd; ++p)
      for (int q = 0; q < nd; ++q) {
        const double spq = S[3 * p + q];  // K_ii += S, K_jj += S^T, K_ij = -S, K_ji = -S^T
        emit(nd * i + p, nd * i + q, spq);
        emit(nd * j + q, nd * j + p, spq);
        emit(nd * i + p, nd * j + q, -spq);
        emit(nd * j + q, nd * i + p, -spq);
      }
  }
}

// The zero-energy modes of an intact, connected lattice: translations, the rigid rotation
// about the centroid (with phi = theta) and, for Allman, the uniform-phi mode (OPT gives it
// energy). Returns the names of the modes that no support restrains, as a sentence.
std::string free_modes(const Lattice& lat, const std::vector<char>& is_prescribed, int nd) {
  const int n = lat.n_nodes();
  const int n_modes = nd == 3 && !uniform_phi_carries_energy(lat.model) ? 4 : 3;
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
  const int nd = dofs_per_node(lat.model);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * static_cast<std::size_t>(lat.n_springs()));
  for_each_spring_entry(lat, nd, [&](int r, int c, double v) { trip.emplace_back(r, c, v); });
  Eigen::SparseMatrix<double> K(nd * lat.n_nodes(), nd * lat.n_nodes());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

void check_supports(const Lattice& lat, const std::vector<PrescribedDof>& prescribed) {
  const int nd = dofs_per_node(lat.model);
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
  const int nd = dofs_per_node(lat.model);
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
  for_each_spring_entry(lat, nd, [&](int r, int c, double v) {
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
