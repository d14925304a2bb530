#include "lsma/fracture/break_pass.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "lsma/core/error.hpp"

namespace lsma {

BreakEvent make_break_event(const Lattice& lat, int s, double time, long step, double strain,
                            double threshold, BreakMode mode) {
  const auto& nd = lat.nodes;
  const int i = lat.springs.i[s], j = lat.springs.j[s];
  BreakEvent ev;
  ev.time = time;
  ev.step = step;
  ev.spring = s;
  ev.x = 0.5 * (nd.x0[i] + nd.x0[j]);
  ev.y = 0.5 * (nd.y0[i] + nd.y0[j]);
  ev.strain = strain;
  ev.threshold = threshold;
  ev.mode = mode;
  return ev;
}

BreakPass::BreakPass(const Lattice& lat, const TriMesh& mesh, std::vector<double> critical_strain,
                     StrainMeasure measure)
    : measure_(measure), critical_(std::move(critical_strain)), rotation_dof_(lat.has_rotation()) {
  const int m = lat.n_springs();
  LSMA_REQUIRE(static_cast<int>(critical_.size()) == m,
               "fracture: critical strains given for " + std::to_string(critical_.size()) +
                   " springs, the lattice has " + std::to_string(m));
  for (int s = 0; s < m; ++s)
    if (std::isfinite(critical_[s])) {
      breakable_.push_back(s);
      const double limit = lat.springs.length0[s] * (1.0 + std::max(critical_[s], 0.0));
      surely_intact_length2_.push_back(limit * limit * (1.0 - 1e-9));
    }
  over_.assign(breakable_.size(), 0);
  over_strain_.assign(breakable_.size(), 0.0);
  if (measure_ == StrainMeasure::principal && !rotation_dof_) {
    std::map<std::pair<int, int>, int> spring_of;
    for (int s = 0; s < m; ++s) spring_of[{lat.springs.i[s], lat.springs.j[s]}] = s;
    spring_tris_.assign(static_cast<std::size_t>(m), {-1, -1});
    tri_ = mesh.tri;
    tri_inverse_.resize(tri_.size());
    for (int e = 0; e < mesh.n_tris(); ++e) {
      const auto& t = tri_[e];
      const double a = mesh.x[t[1]] - mesh.x[t[0]], b = mesh.x[t[2]] - mesh.x[t[0]];
      const double c = mesh.y[t[1]] - mesh.y[t[0]], d = mesh.y[t[2]] - mesh.y[t[0]];
      const double det = a * d - b * c;
      tri_inverse_[e] = {d / det, -b / det, -c / det, a / det};
      for (int k = 0; k < 3; ++k) {
        int p = t[k], q = t[(k + 1) % 3];
        if (p > q) std::swap(p, q);
        auto it = spring_of.find({p, q});
        if (it == spring_of.end()) continue;
        auto& slot = spring_tris_[it->second];
        (slot[0] < 0 ? slot[0] : slot[1]) = e;
      }
    }
  }
}

// Polar angle of the deformation gradient of triangle e: atan2(F21 - F12, F11 + F22).
double BreakPass::triangle_rotation(int e, const Lattice& lat, const double* u,
                                    const double* v) const {
  const auto& t = tri_[e];
  const auto& nd = lat.nodes;
  auto cx = [&](int k) { return nd.x0[t[k]] + u[t[k]] - nd.x0[t[0]] - u[t[0]]; };
  auto cy = [&](int k) { return nd.y0[t[k]] + v[t[k]] - nd.y0[t[0]] - v[t[0]]; };
  const auto& G = tri_inverse_[e];  // F = [c1 c2] G
  const double F11 = cx(1) * G[0] + cx(2) * G[2], F12 = cx(1) * G[1] + cx(2) * G[3];
  const double F21 = cy(1) * G[0] + cy(2) * G[2], F22 = cy(1) * G[1] + cy(2) * G[3];
  return std::atan2(F21 - F12, F11 + F22);
}

double BreakPass::strain(const Lattice& lat, int s, const double* u, const double* v,
                         const double* phi, StrainMeasure measure) const {
  const auto& nd = lat.nodes;
  const int i = lat.springs.i[s], j = lat.springs.j[s];
  const double X = nd.x0[j] - nd.x0[i], Y = nd.y0[j] - nd.y0[i];
  const double cx = X + u[j] - u[i], cy = Y + v[j] - v[i];
  const double L0 = lat.springs.length0[s];
  const double eps_n =
      (std::sqrt(cx * cx + cy * cy) - L0) / L0;  // no hypot: no overflow here, and 3x faster
  if (measure == StrainMeasure::normal) return eps_n;
  const double chord_rotation = std::atan2(X * cy - Y * cx, X * cx + Y * cy);
  double reference = 0;
  if (rotation_dof_) {
    reference = 0.5 * (phi[i] + phi[j]);
  } else if (!spring_tris_.empty()) {
    const auto& st = spring_tris_[s];
    reference = triangle_rotation(st[0], lat, u, v);
    if (st[1] >= 0)
      reference += 0.5 * std::remainder(triangle_rotation(st[1], lat, u, v) - reference, 2 * M_PI);
  }
  const double g = std::remainder(chord_rotation - reference, 2 * M_PI);
  return 0.5 * eps_n + std::sqrt(0.25 * eps_n * eps_n + g * g);
}

int BreakPass::run(Lattice& lat, const double* u, const double* v, const double* phi, double time,
                   long step, std::vector<BreakEvent>& log) {
  const int nb = static_cast<int>(breakable_.size());
  const SpringState* state = lat.springs.state.data();
  const bool normal = measure_ == StrainMeasure::normal;
  int any = 0;
#pragma omp parallel for schedule(static) reduction(+ : any)
  for (int k = 0; k < nb; ++k) {
    const int s = breakable_[k];
    over_[k] = 0;
    if (state[s] != SpringState::intact) continue;
    if (normal) {  // the chord's squared length against surely_intact_length2_
      const auto& nd = lat.nodes;
      const int i = lat.springs.i[s], j = lat.springs.j[s];
      const double cx = nd.x0[j] - nd.x0[i] + u[j] - u[i], cy = nd.y0[j] - nd.y0[i] + v[j] - v[i];
      if (cx * cx + cy * cy <= surely_intact_length2_[k]) continue;
    }
    // Compression never breaks a spring, whatever the measure: the chord must be stretched.
    // The cheap normal strain decides that first (and alone, for the normal measure).
    const double e_n = strain(lat, s, u, v, phi, StrainMeasure::normal);
    if (!(e_n > 0)) continue;
    const double e = measure_ == StrainMeasure::normal ? e_n : strain(lat, s, u, v, phi, measure_);
    if (e > critical_[s]) {
      over_[k] = 1;
      over_strain_[k] = e;
      ++any;
    }
  }
  if (!any) return 0;
  int broken = 0;
  for (int k = 0; k < nb; ++k) {
    if (!over_[k]) continue;
    const int s = breakable_[k];
    lat.springs.state[s] = SpringState::broken;
    const BreakEvent ev = make_break_event(
        lat, s, time, step, over_strain_[k], critical_[s],
        measure_ == StrainMeasure::normal ? BreakMode::normal : BreakMode::principal);
    log.push_back(ev);
    ++broken;
  }
  return broken;
}

}  // namespace lsma
