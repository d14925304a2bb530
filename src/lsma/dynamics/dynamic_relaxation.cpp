#include "lsma/dynamics/dynamic_relaxation.hpp"

#include <array>
#include <cmath>
#include <vector>

#include "lsma/core/deterministic_sum.hpp"
#include "lsma/dynamics/stable_time_step.hpp"
#include "lsma/forces/linear_kernel.hpp"

namespace lsma {

RelaxationResult relax_to_equilibrium(Lattice& lat, const BoundaryConditions& bc, double tol,
                                      long max_iterations) {
  const int n = lat.n_nodes();
  const int nd = lat.dofs_per_node;
  const double s = 0.9;
  const std::vector<double> rows = gershgorin_row_sums(lat);
  std::vector<char> fixed(3 * static_cast<std::size_t>(n), 0);
  std::array<double*, 3> x = {lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data()};
  for (const auto& p : bc.prescribed)
    if (p.dof < nd) {
      fixed[3 * static_cast<std::size_t>(p.node) + p.dof] = 1;
      x[p.dof][p.node] = p.value;
    }
  std::vector<double> mass(3 * static_cast<std::size_t>(n), 0.0);
  for (std::size_t r = 0; r < mass.size(); ++r)
    mass[r] = rows[r] > 0 ? rows[r] / (4.0 * s * s) : 1.0;
  const std::array<const double*, 3> fext = {bc.fx.data(), bc.fy.data(), bc.moment.data()};
  std::array<std::vector<double>, 3> f, vel;
  for (int k = 0; k < 3; ++k) {
    f[k].assign(n, 0.0);
    vel[k].assign(n, 0.0);
  }
  SpringForceKernel kernel;
  auto residual = [&](int a, int k) { return f[k][a] + fext[k][a]; };
  auto free_norm2 = [&](auto term) {
    double sum = 0;
    for (int k = 0; k < nd; ++k)
      sum += deterministic_sum(
          n, [&](int a) { return fixed[3 * static_cast<std::size_t>(a) + k] ? 0.0 : term(a, k); });
    return sum;
  };

  RelaxationResult out;
  kernel.compute(lat, x[0], x[1], x[2], f[0].data(), f[1].data(), f[2].data());
  double scale = std::sqrt(free_norm2([&](int a, int k) { return fext[k][a] * fext[k][a]; }));
  if (scale == 0.0) scale = std::sqrt(free_norm2([&](int a, int k) { return f[k][a] * f[k][a]; }));
  if (scale == 0.0) {
    out.converged = true;
    return out;
  }
  // Damped central differences with dt = 1 (Underwood's adaptive dynamic relaxation):
  //   v <- ((2 - c) v + 2 r / m) / (2 + c),   x <- x + v,   r = f_int + f_ext,
  // with c = 2 omega_0 and omega_0^2 = (x^T K x) / (x^T M x), the Rayleigh quotient of the
  // current displacement (x^T K x = -x^T f_int for linear springs): critical damping of the
  // mode the solution is made of. The first step from rest is half a kick.
  bool first = true;
  for (long it = 0; it < max_iterations; ++it) {
    const double r =
        std::sqrt(free_norm2([&](int a, int k) { return residual(a, k) * residual(a, k); })) /
        scale;
    out.iterations = it;
    out.relative_residual = r;
    if (r < tol) {
      out.converged = true;
      return out;
    }
    const double xkx = -free_norm2([&](int a, int k) { return x[k][a] * f[k][a]; });
    const double xmx = free_norm2([&](int a, int k) {
      return mass[3 * static_cast<std::size_t>(a) + k] * x[k][a] * x[k][a];
    });
    const double c = (xkx > 0 && xmx > 0) ? std::min(1.9, 2.0 * std::sqrt(xkx / xmx)) : 0.0;
    const double keep = first ? 0.0 : (2.0 - c) / (2.0 + c);
    const double kick = first ? 0.5 : 2.0 / (2.0 + c);
    first = false;
    for (int k = 0; k < nd; ++k) {
      double* xk = x[k];
      double* vk = vel[k].data();
      const double* fk = f[k].data();
      const double* fe = fext[k];
#pragma omp parallel for schedule(static)
      for (int a = 0; a < n; ++a) {
        const std::size_t g = 3 * static_cast<std::size_t>(a) + k;
        if (fixed[g]) continue;
        vk[a] = keep * vk[a] + kick * (fk[a] + fe[a]) / mass[g];
        xk[a] += vk[a];
      }
    }
    kernel.compute(lat, x[0], x[1], x[2], f[0].data(), f[1].data(), f[2].data());
  }
  return out;
}

}  // namespace lsma
