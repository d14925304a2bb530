#include "lsma/run/run_guard.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace lsma {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// Whether every |x[a]| <= limit (limit = inf: whether every x[a] is finite). Branch-free over
// the array, so that the common case (all good) is one vectorised read; NaN fails both
// comparisons.
bool all_within(const double* x, int n, double limit) {
  if (!x) return true;
  bool ok = true;
  if (limit == inf) {
    for (int a = 0; a < n; ++a) ok &= x[a] - x[a] == 0.0;  // false for inf and NaN
  } else {
    for (int a = 0; a < n; ++a) ok &= std::abs(x[a]) <= limit;
  }
  return ok;
}

// The first index at which all_within fails (n when none).
int first_outside(const double* x, int n, double limit) {
  for (int a = 0; a < n; ++a)
    if (!(std::abs(x[a]) <= limit) || !std::isfinite(x[a])) return a;
  return n;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

}  // namespace

std::string GuardTrip::message() const {
  std::string s = "step " + std::to_string(step) + " (t = " + number(time) + " s): " + quantity;
  if (node >= 0)
    s += " of point " + std::to_string(node) + " at (" + number(x0) + ", " + number(y0) + ")";
  const bool energy = node < 0;
  const std::string unit = energy                               ? " J"
                           : quantity == "u" || quantity == "v" ? " m"
                           : quantity == "phi"                  ? " rad"
                           : quantity == "velocity of phi"      ? " rad/s"
                           : quantity.rfind("velocity", 0) == 0 ? " m/s"
                                                                : "";
  s += " is " + number(value) + (std::isfinite(value) ? unit : "");
  if (!std::isfinite(value) || limit == inf) return s + " (not finite)";
  s += ", beyond the limit " + number(limit) + unit;
  s += energy ? " (" + number(RunGuard::energy_factor) +
                    " x the energy scale W, the largest |external work| so far or the initial "
                    "energy)"
              : " (" + number(RunGuard::displacement_factor) + " x the body's size " +
                    number(limit / RunGuard::displacement_factor) + " m)";
  return s;
}

RunGuard::RunGuard(const Lattice& lat)
    : x0_(lat.nodes.x0.data()), y0_(lat.nodes.y0.data()), n_(lat.n_nodes()) {
  if (n_ == 0) return;
  const auto [xmin, xmax] = std::minmax_element(lat.nodes.x0.begin(), lat.nodes.x0.end());
  const auto [ymin, ymax] = std::minmax_element(lat.nodes.y0.begin(), lat.nodes.y0.end());
  size_ = std::hypot(*xmax - *xmin, *ymax - *ymin);
}

bool RunGuard::points_within(const int* at, int n, const double* u, const double* v,
                             const double* phi, const double* vu, const double* vv,
                             const double* vphi) const {
  const double lim = displacement_limit();
  bool ok = true;
  for (int k = 0; k < n; ++k) {
    const int a = at[k];
    ok &= std::abs(u[a]) <= lim && std::abs(v[a]) <= lim;  // false for NaN
    ok &= vu[a] - vu[a] == 0.0 && vv[a] - vv[a] == 0.0;    // false for inf and NaN
    if (phi) ok &= phi[a] - phi[a] == 0.0;
    if (vphi) ok &= vphi[a] - vphi[a] == 0.0;
  }
  return ok;
}

std::optional<GuardTrip> RunGuard::check(long step, const EnergyLedger& e, const double* u,
                                         const double* v, const double* phi, const double* vu,
                                         const double* vv, const double* vphi) {
  const double lim = displacement_limit();
  GuardTrip trip;
  trip.step = step;
  trip.time = e.time;

  // 1. The points: the first of them (lowest index) that breaks a rule, and its first quantity.
  struct Field {
    const double* x;
    const char* name;
    double limit;
  };
  const Field fields[] = {{u, "u", lim},
                          {v, "v", lim},
                          {phi, "phi", inf},
                          {vu, "velocity of u", inf},
                          {vv, "velocity of v", inf},
                          {vphi, "velocity of phi", inf}};
  int worst = n_;
  for (const Field& f : fields)
    if (!all_within(f.x, n_, f.limit)) worst = std::min(worst, first_outside(f.x, n_, f.limit));
  if (worst < n_) {
    for (const Field& f : fields) {
      if (!f.x || (std::abs(f.x[worst]) <= f.limit && std::isfinite(f.x[worst]))) continue;
      trip.node = worst;
      trip.x0 = x0_[worst];
      trip.y0 = y0_[worst];
      trip.quantity = f.name;
      trip.value = f.x[worst];
      trip.limit = f.limit;
      return trip;
    }
  }

  // 2. The ledger: every term finite, then the energies against W.
  const std::pair<const char*, double> terms[] = {
      {"translational kinetic energy", e.kinetic_translational},
      {"rotational kinetic energy", e.kinetic_rotational},
      {"elastic energy", e.elastic},
      {"external work", e.external_work},
      {"damping dissipation", e.damping_dissipation},
      {"fracture dissipation", e.fracture_dissipation},
      {"softening dissipation", e.softening_dissipation},
      {"contact energy", e.contact_energy},
      {"friction dissipation", e.friction_dissipation},
      {"wall kinetic energy", e.wall_kinetic},
      {"wall spring energy", e.wall_spring},
      {"wall work", e.wall_work},
      {"initial energy", e.initial_total}};
  for (const auto& [name, value] : terms)
    if (!std::isfinite(value)) {
      trip.quantity = name;
      trip.value = value;
      trip.limit = inf;
      return trip;
    }
  max_work_ = std::max(max_work_, std::abs(e.external_work));
  scale_ = std::max(max_work_, std::abs(e.initial_total));
  if (scale_ == 0) return std::nullopt;
  const double energy_limit = energy_factor * scale_;
  const std::pair<const char*, double> energies[] = {
      {"kinetic energy", e.kinetic_translational + e.kinetic_rotational},
      {"elastic energy", e.elastic},
      {"total energy", e.total()},
      {"damping dissipation", e.damping_dissipation},
      {"fracture dissipation", e.fracture_dissipation},
      {"softening dissipation", e.softening_dissipation},
      {"friction dissipation", e.friction_dissipation}};
  for (const auto& [name, value] : energies)
    if (!(std::abs(value) <= energy_limit)) {
      trip.quantity = name;
      trip.value = value;
      trip.limit = energy_limit;
      return trip;
    }
  return std::nullopt;
}

}  // namespace lsma
