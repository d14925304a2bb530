#include "lsma/statics/newton_solver.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>

#include "lsma/core/error.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/forces/reference_forces.hpp"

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

// r = f_int + f_ext. Its value comes from the double kernels, written to avoid cancelling
// the reference geometry against small displacements (the attainable residual of a slender
// lattice depends on it); its derivatives come from the complex generic forms.
struct Residual {
  const Lattice& lat;
  const ExternalForces& external;
  std::vector<Complex> cu, cv, cphi, fu, fv, fphi;
  std::vector<double> ru, rv, rphi;
  NodeFrameForceKernel frame;
  SpringForceKernel linear;
  NodeFrame frame_kind;
  const ElementBlocks* elements;
  Residual(const Lattice& l, const ExternalForces& e, NodeFrame f, const ElementBlocks* eb)
      : lat(l),
        external(e),
        cu(l.n_nodes()),
        cv(l.n_nodes()),
        cphi(l.n_nodes()),
        fu(l.n_nodes()),
        fv(l.n_nodes()),
        fphi(l.n_nodes()),
        ru(l.n_nodes()),
        rv(l.n_nodes()),
        rphi(l.n_nodes()),
        frame(f),
        frame_kind(f),
        elements(eb) {}
  void evaluate_value() {
    const auto& nd = lat.nodes;
    if (elements)
      element_corotated_forces(*elements, nd, nd.u.data(), nd.v.data(), nd.phi.data(), ru.data(),
                               rv.data(), rphi.data());
    else if (lat.has_rotation())
      frame.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), ru.data(), rv.data(),
                    rphi.data());
    else
      linear.compute(lat, nd.u.data(), nd.v.data(), nd.phi.data(), ru.data(), rv.data(),
                     rphi.data());
    if (!external) return;
    load_state();
    for (int a = 0; a < lat.n_nodes(); ++a) fu[a] = fv[a] = fphi[a] = 0.0;
    external(lat, cu.data(), cv.data(), fu.data(), fv.data(), fphi.data());
    for (int a = 0; a < lat.n_nodes(); ++a) {
      ru[a] += fu[a].real();
      rv[a] += fv[a].real();
      rphi[a] += fphi[a].real();
    }
  }
  void load_state() {
    for (int a = 0; a < lat.n_nodes(); ++a) {
      cu[a] = lat.nodes.u[a];
      cv[a] = lat.nodes.v[a];
      cphi[a] = lat.nodes.phi[a];
    }
  }
  void evaluate() {
    if (elements)
      element_corotated_forces(*elements, lat.nodes, cu.data(), cv.data(), cphi.data(), fu.data(),
                               fv.data(), fphi.data());
    else if (lat.has_rotation())
      node_frame_forces_generic(lat, cu.data(), cv.data(), cphi.data(), fu.data(), fv.data(),
                                fphi.data(), frame_kind);
    else
      linear_forces_generic(lat, cu.data(), cv.data(), cphi.data(), fu.data(), fv.data(),
                            fphi.data());
    if (external) external(lat, cu.data(), cv.data(), fu.data(), fv.data(), fphi.data());
  }
  Complex& x(int a, int k) { return k == 0 ? cu[a] : k == 1 ? cv[a] : cphi[a]; }
  double r(int a, int k) const { return k == 0 ? ru[a] : k == 1 ? rv[a] : rphi[a]; }
  double dr(int a, int k) const { return (k == 0 ? fu[a] : k == 1 ? fv[a] : fphi[a]).imag(); }
};

}  // namespace

NewtonResult solve_nonlinear_static(Lattice& lat, const std::vector<PrescribedDof>& prescribed,
                                    const ExternalForces& external, const NewtonOptions& options) {
  const int n = lat.n_nodes();
  const int nd = lat.dofs_per_node;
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
  const double h = 1e-30;  // complex step: no subtraction, so it can be tiny

  LSMA_REQUIRE(!options.element_forces || !lat.elements.empty(),
               "element co-rotated forces need the lattice's triangle blocks (add_element_blocks)");
  Residual res(lat, external, options.frame, options.element_forces ? &lat.elements : nullptr);
  auto free_norm = [&]() {
    double s = 0;
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) s += res.r(a, k) * res.r(a, k);
    return std::sqrt(s);
  };
  auto evaluate_real = [&]() { res.evaluate_value(); };
  // Load scale: the external forces alone at the current state.
  double scale = 0;
  if (external) {
    std::vector<Complex> zero(n), ex(n), ey(n), em(n);
    res.load_state();
    external(lat, res.cu.data(), res.cv.data(), ex.data(), ey.data(), em.data());
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) scale += std::norm(k == 0 ? ex[a] : k == 1 ? ey[a] : em[a]);
  }
  scale = std::sqrt(scale);

  NewtonResult out;
  evaluate_real();
  if (scale == 0) scale = std::max(free_norm(), 1e-300);
  const auto& adj = lat.adjacency;
  double previous = 1e300;
  for (int it = 0;; ++it) {
    out.iterations = it;
    out.relative_residual = free_norm() / scale;
    if (out.relative_residual < options.tolerance ||
        (out.relative_residual > 0.5 * previous &&
         out.relative_residual < options.floor_tolerance)) {
      out.converged = true;
      return out;
    }
    previous = out.relative_residual;
    if (it == options.max_iterations) return out;
    Eigen::VectorXd rhs(n_free);
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) rhs[index[3 * a + k]] = res.r(a, k);
    // Tangent T = -dr/dd by the complex step, one colour and DOF at a time.
    std::vector<Eigen::Triplet<double>> trip;
    res.load_state();
    for (int c = 0; c < n_colours; ++c)
      for (int k = 0; k < nd; ++k) {
        for (int a : by_colour[c]) res.x(a, k) += Complex(0.0, h);
        res.evaluate();
        for (int a : by_colour[c]) res.x(a, k) = res.x(a, k).real();
        for (int b : by_colour[c]) {
          const int col = index[3 * b + k];
          if (col < 0) continue;
          auto put = [&](int row_node) {
            for (int q = 0; q < nd; ++q) {
              const int row = index[3 * row_node + q];
              if (row >= 0) trip.emplace_back(row, col, -res.dr(row_node, q) / h);
            }
          };
          put(b);
          for (int l = adj.offset[b]; l < adj.offset[b + 1]; ++l) {
            const int s = adj.slot[l] / 2;
            put(lat.springs.i[s] == b ? lat.springs.j[s] : lat.springs.i[s]);
          }
        }
      }
    evaluate_real();
    Eigen::SparseMatrix<double> T(n_free, n_free);
    T.setFromTriplets(trip.begin(), trip.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(T);
    if (lu.info() != Eigen::Success) {
      if (it == 0)
        throw SolveError(
            "nonlinear static: the tangent stiffness is singular (are the supports enough?)");
      return out;  // lost: the caller may take a smaller load step
    }
    const Eigen::VectorXd step = lu.solve(rhs);  // T step = r  ->  d += step
    // Full Newton steps: on a slender lattice the first step of a load increment raises |r|
    // (it rotates fibres without shortening them, an axial residual of order EA theta^2)
    // and the next removes it; a line search on |r| would refuse that step and crawl.
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) x[k][a] += step[index[3 * a + k]];
    evaluate_real();
    const double taken = 1.0;
    double d2 = 0;
    for (int a = 0; a < n; ++a)
      for (int k = 0; k < nd; ++k)
        if (index[3 * a + k] >= 0) d2 += x[k][a] * x[k][a];
    out.relative_step = taken * step.norm() / std::max(std::sqrt(d2), 1e-300);
    if (!std::isfinite(free_norm())) return out;
  }
}

}  // namespace lsma
