#include "lsma/statics/newton_solver.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include "lsma/core/error.hpp"
#include "lsma/dynamics/node_frame_forces.hpp"
#include "lsma/dynamics/spring_forces.hpp"

namespace lsma {

std::vector<int> distance2_colouring(const Lattice& lat, int* n_colours) {
  const int n = lat.n_nodes();
  const auto& adj = lat.adjacency;
  auto other = [&](int a, int k) {
    const int s = adj.slot[k] / 2;
    return lat.springs.i[s] == a ? lat.springs.j[s] : lat.springs.i[s];
  };
  std::vector<int> colour(n, -1), mark;
  int colours = 0;
  for (int a = 0; a < n; ++a) {
    mark.assign(colours + 1, 0);
    for (int k = adj.offset[a]; k < adj.offset[a + 1]; ++k) {
      const int b = other(a, k);
      if (colour[b] >= 0) mark[colour[b]] = 1;
      for (int l = adj.offset[b]; l < adj.offset[b + 1]; ++l) {
        const int c = other(b, l);
        if (colour[c] >= 0) mark[colour[c]] = 1;
      }
    }
    int c = 0;
    while (c < colours && mark[c]) ++c;
    colour[a] = c;
    colours = std::max(colours, c + 1);
  }
  if (n_colours) *n_colours = colours;
  return colour;
}

namespace {

struct Residual {
  Lattice& lat;
  const ExternalForces& external;
  NodeFrameForceKernel frame;
  SpringForceKernel linear;
  std::vector<double> fu, fv, fphi;
  explicit Residual(Lattice& l, const ExternalForces& e)
      : lat(l), external(e), fu(l.n_nodes()), fv(l.n_nodes()), fphi(l.n_nodes()) {}
  // r = f_int + f_ext at the lattice's displacement, into fu, fv, fphi.
  void evaluate() {
    auto& nd = lat.nodes;
    if (has_rotation(lat.model))
      frame.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fu.data(), fv.data(), fphi.data());
    else
      linear.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), fu.data(), fv.data(), fphi.data());
    if (external) external(lat, fu.data(), fv.data(), fphi.data());
  }
  double& r(int a, int k) { return k == 0 ? fu[a] : k == 1 ? fv[a] : fphi[a]; }
};

}  // namespace

NewtonResult solve_nonlinear_static(Lattice& lat, const std::vector<PrescribedDof>& prescribed,
                                    const ExternalForces& external, const NewtonOptions& options) {
  const int n = lat.n_nodes();
  const int nd = dofs_per_node(lat.model);
  double* x[3] = {lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data()};
  std::vector<int> index(3 * static_cast<std::size_t>(n), 0);  // free index, -1 prescribed
  for (const auto& p : prescribed)
    if (p.dof < nd) {
      index[3 * p.node + p.dof] = -1;
      x[p.dof][p.node] = p.value;
    }
  int n_free = 0;
  for (int a = 0; a < n; ++a)
    for (int k = 0; k < 3; ++k) {
      auto& g = index[3 * a + k];
      g = (k < nd && g == 0) ? n_free++ : -1;
    }
  int n_colours = 0;
  const std::vector<int> colour = distance2_colouring(lat, &n_colours);
  std::vector<std::vector<int>> by_colour(n_colours);  // setup only, not per iteration
  for (int a = 0; a < n; ++a) by_colour[colour[a]].push_back(a);
  double h_len = 0;
  for (double l : lat.springs.length0) h_len += l / lat.n_springs();
  const double h[3] = {1e-6 * h_len, 1e-6 * h_len, 1e-6};  // FD steps: u, v [m], phi [rad]

  Residual res(lat, external);
  auto free_norm = [&]() {
    double s = 0;
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) s += res.r(a, k) * res.r(a, k);
    return std::sqrt(s);
  };
  // Load scale: the external forces alone at the current state.
  std::vector<double> ex(n, 0.0), ey(n, 0.0), em(n, 0.0);
  if (external) external(lat, ex.data(), ey.data(), em.data());
  double scale = 0;
  for (int a = 0; a < n; ++a)
    for (int k = 0; k < nd; ++k)
      if (index[3 * a + k] >= 0) {
        const double f = k == 0 ? ex[a] : k == 1 ? ey[a] : em[a];
        scale += f * f;
      }
  scale = std::sqrt(scale);

  NewtonResult out;
  res.evaluate();
  if (scale == 0) scale = std::max(free_norm(), 1e-300);
  const auto& adj = lat.adjacency;
  std::vector<double> plus_u(n), plus_v(n), plus_phi(n);
  double previous = 1e300;
  for (int it = 0;; ++it) {
    out.iterations = it;
    out.relative_residual = free_norm() / scale;
    if (out.relative_residual < options.tolerance ||
        (out.relative_residual > 0.5 * previous && out.relative_residual < options.floor_tolerance)) {
      out.converged = true;
      return out;
    }
    previous = out.relative_residual;
    if (it == options.max_iterations) return out;
    Eigen::VectorXd rhs(n_free);
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) rhs[index[3 * a + k]] = res.r(a, k);
    // Tangent T = -dr/dd by coloured central differences.
    std::vector<Eigen::Triplet<double>> trip;
    for (int c = 0; c < n_colours; ++c)
      for (int k = 0; k < nd; ++k) {
        for (int a : by_colour[c]) x[k][a] += h[k];
        res.evaluate();
        plus_u = res.fu;
        plus_v = res.fv;
        plus_phi = res.fphi;
        for (int a : by_colour[c]) x[k][a] -= 2 * h[k];
        res.evaluate();
        for (int a : by_colour[c]) x[k][a] += h[k];
        for (int b : by_colour[c]) {
          const int col = index[3 * b + k];
          if (col < 0) continue;
          auto put = [&](int row_node) {
            for (int q = 0; q < nd; ++q) {
              const int row = index[3 * row_node + q];
              if (row < 0) continue;
              const double* P = q == 0 ? plus_u.data() : q == 1 ? plus_v.data() : plus_phi.data();
              const double* M = q == 0 ? res.fu.data() : q == 1 ? res.fv.data() : res.fphi.data();
              trip.emplace_back(row, col, -(P[row_node] - M[row_node]) / (2 * h[k]));
            }
          };
          put(b);
          for (int l = adj.offset[b]; l < adj.offset[b + 1]; ++l) {
            const int s = adj.slot[l] / 2;
            put(lat.springs.i[s] == b ? lat.springs.j[s] : lat.springs.i[s]);
          }
        }
      }
    Eigen::SparseMatrix<double> T(n_free, n_free);
    T.setFromTriplets(trip.begin(), trip.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(T);
    if (lu.info() != Eigen::Success) {
      if (it == 0) throw SolveError("nonlinear static: the tangent stiffness is singular (are the supports enough?)");
      return out;  // lost: the caller may take a smaller load step
    }
    const Eigen::VectorXd step = lu.solve(rhs);  // T step = r  ->  d += step
    // Backtracking line search on |r|: far from equilibrium (a large load increment on a
    // slender, geometrically nonlinear lattice) the full step can overshoot.
    const double r0 = free_norm();
    double alpha = 1.0, taken = 0.0;
    for (int tries = 0; tries < 12; ++tries) {
      for (int a = 0; a < n; ++a)
        for (int k = 0; k < nd; ++k)
          if (index[3 * a + k] >= 0) x[k][a] += (alpha - taken) * step[index[3 * a + k]];
      taken = alpha;
      res.evaluate();
      const double r1 = free_norm();
      if (std::isfinite(r1) && (r1 < r0 || r1 < options.tolerance * scale)) break;
      alpha *= 0.5;
    }
    double d2 = 0;
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) d2 += x[k][a] * x[k][a];
    out.relative_step = taken * step.norm() / std::max(std::sqrt(d2), 1e-300);
    if (!std::isfinite(free_norm())) return out;
  }
}

}  // namespace lsma
