// Spring breaking (docs/model.md §6): strengths, the strain measures, the break pass, contact of
// broken springs, and fracture in explicit dynamics (energy ledger, thread independence).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "../dynamics/dynamics_test_util.hpp"
#include "lsma/core/error.hpp"
#include "lsma/forces/reference_forces.hpp"
#include "lsma/fracture/break_log.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/mapping/born_model.hpp"
#include "lsma/mapping/element_blocks.hpp"

namespace lsma {
namespace {

using test::steel_plate;

std::vector<double> uniform_strain(const Lattice& lat, double eps) {
  return std::vector<double>(static_cast<std::size_t>(lat.n_springs()), eps);
}

TEST(Strength, WeibullFactorsHaveMeanOneAndTheWeibullVariance) {
  // E[w] = 1 by the choice of lambda; Var[w] = Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1.
  for (double m : {3.0, 6.0, 12.0}) {
    const double lambda = 1.0 / std::tgamma(1.0 + 1.0 / m);
    const int N = 200000;
    double s = 0, s2 = 0;
    for (int k = 0; k < N; ++k) {
      const double w = lambda * std::pow(-std::log1p(-strength_uniform(7, k)), 1.0 / m);
      s += w;
      s2 += w * w;
    }
    const double mean = s / N, var = s2 / N - mean * mean;
    const double var_theory =
        std::tgamma(1.0 + 2.0 / m) / std::pow(std::tgamma(1.0 + 1.0 / m), 2) - 1.0;
    EXPECT_NEAR(mean, 1.0, 3.0 * std::sqrt(var_theory / N) + 1e-12) << "m = " << m;
    EXPECT_NEAR(var / var_theory, 1.0, 0.02) << "m = " << m;
  }
}

TEST(Strength, FieldDependsOnSeedAndSpringOnly) {
  auto p = steel_plate(ElementModel::lsma, 0.1, 0.02, 20, 4);
  StrengthOptions o;
  o.critical_strain_by_region = {1e-4};
  o.weibull_modulus = 6;
  o.weibull_seed = 42;
  const auto a = spring_critical_strains(p.lattice, o);
  const auto b = spring_critical_strains(p.lattice, o);
  EXPECT_EQ(a, b);
  o.weibull_seed = 43;
  EXPECT_NE(a, spring_critical_strains(p.lattice, o));
  EXPECT_GT(*std::max_element(a.begin(), a.end()), 1.2 * *std::min_element(a.begin(), a.end()));
  o.weibull_modulus = 0;
  for (double e : spring_critical_strains(p.lattice, o)) EXPECT_EQ(e, 1e-4);
}

TEST(Strength, BondedInterfacesAndRegionsWithoutStrengthNeverBreak) {
  auto p = steel_plate(ElementModel::lsma, 0.1, 0.02, 20, 4);
  Lattice& lat = p.lattice;
  // Pretend the right half is a second region bounded by an interface.
  for (int s = 0; s < lat.n_springs(); ++s) {
    const double xm = 0.5 * (lat.nodes.x0[lat.springs.i[s]] + lat.nodes.x0[lat.springs.j[s]]);
    lat.springs.region[s] = xm > 0.05 ? 1 : 0;
    lat.springs.on_interface[s] = std::abs(xm - 0.05) < 1e-9;
  }
  StrengthOptions o;
  o.critical_strain_by_region = {1e-4, 0.0};  // region 1 (steel) never breaks
  const auto eps = spring_critical_strains(lat, o);
  int interface = 0;
  for (int s = 0; s < lat.n_springs(); ++s) {
    if (lat.springs.region[s] == 1 || lat.springs.on_interface[s]) {
      EXPECT_TRUE(std::isinf(eps[s]));
      interface += lat.springs.on_interface[s];
    } else {
      EXPECT_EQ(eps[s], 1e-4);
    }
  }
  EXPECT_GT(interface, 0);
  o.bonded_interfaces = false;
  const auto eps2 = spring_critical_strains(lat, o);
  for (int s = 0; s < lat.n_springs(); ++s)
    if (lat.springs.on_interface[s] && lat.springs.region[s] == 0) {
      EXPECT_EQ(eps2[s], 1e-4);
    }
  o.critical_strain_by_region = {1e-4};
  EXPECT_THROW(spring_critical_strains(lat, o), InternalError);  // the caller's bug, not input
}

// Uniaxial stretch u = e x: a spring along (X, Y) has the exact chord length
// sqrt(((1 + e) X)^2 + Y^2); it breaks exactly when that strain passes eps_t.
TEST(BreakPass, UniaxialStretchBreaksExactlyTheSpringsAboveThreshold) {
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    auto p = steel_plate(model, 0.1, 0.02, 10, 2, DiagonalPattern::crossed);
    Lattice& lat = p.lattice;
    const int n = lat.n_nodes();
    const double e = 1.5e-3, eps_t = 1e-3;
    std::vector<double> u(n), v(n, 0.0), phi(n, 0.0);
    for (int a = 0; a < n; ++a) u[a] = e * lat.nodes.x0[a];
    BreakPass pass(lat, p.mesh, uniform_strain(lat, eps_t), StrainMeasure::normal);
    std::vector<BreakEvent> log;
    const int broken = pass.run(lat, u.data(), v.data(), phi.data(), 1.0, 3, log);
    int expected = 0;
    for (int s = 0; s < lat.n_springs(); ++s) {
      const double X = lat.nodes.x0[lat.springs.j[s]] - lat.nodes.x0[lat.springs.i[s]];
      const double Y = lat.nodes.y0[lat.springs.j[s]] - lat.nodes.y0[lat.springs.i[s]];
      const double strain = std::hypot((1 + e) * X, Y) / std::hypot(X, Y) - 1;
      const bool should = strain > eps_t;
      expected += should;
      EXPECT_EQ(lat.springs.state[s] == SpringState::broken, should) << s;
    }
    EXPECT_EQ(broken, expected);
    EXPECT_GT(expected, 0);
    ASSERT_EQ(static_cast<int>(log.size()), broken);
    for (std::size_t k = 1; k < log.size(); ++k) EXPECT_LT(log[k - 1].spring, log[k].spring);
    EXPECT_EQ(log[0].step, 3);
    EXPECT_GT(log[0].strain, eps_t);
    // Broken springs stay broken and are not logged again.
    EXPECT_EQ(pass.run(lat, u.data(), v.data(), phi.data(), 2.0, 4, log), 0);
    // Compression never breaks a spring.
    for (int a = 0; a < n; ++a) u[a] = -10 * e * lat.nodes.x0[a];
    EXPECT_EQ(pass.run(lat, u.data(), v.data(), phi.data(), 3.0, 5, log), 0);
  }
}

TEST(BreakPass, RigidRotationsBreakNothingWithEitherMeasure) {
  for (auto model : {ElementModel::lsma, ElementModel::cst})
    for (auto measure : {StrainMeasure::normal, StrainMeasure::principal})
      for (double deg : {1.0, 30.0, 90.0, 180.0, 270.0}) {
        auto p = steel_plate(model, 0.1, 0.02, 10, 2);
        Lattice& lat = p.lattice;
        const int n = lat.n_nodes();
        const double th = deg * M_PI / 180, c = std::cos(th), s = std::sin(th);
        std::vector<double> u(n), v(n), phi(n, th);
        for (int a = 0; a < n; ++a) {
          const double X = lat.nodes.x0[a] + 0.3, Y = lat.nodes.y0[a] - 0.2;  // about a far point
          u[a] = c * X - s * Y - X;
          v[a] = s * X + c * Y - Y;
        }
        BreakPass pass(lat, p.mesh, uniform_strain(lat, 1e-9), measure);
        std::vector<BreakEvent> log;
        EXPECT_EQ(pass.run(lat, u.data(), v.data(), phi.data(), 0, 1, log), 0) << deg;
        for (int k = 0; k < lat.n_springs(); ++k)
          EXPECT_LT(std::abs(pass.strain(lat, k, u.data(), v.data(), phi.data(), measure)), 1e-12);
      }
}

// Simple shear u = g y with the material rotation omega = -g/2: a horizontal spring keeps
// its length (normal strain 0) while its principal strain is the continuum's, g/2.
TEST(BreakPass, PrincipalMeasureSeesShearThatTheNormalMeasureMisses) {
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    auto p = steel_plate(model, 0.1, 0.02, 10, 2);
    Lattice& lat = p.lattice;
    const int n = lat.n_nodes();
    const double g = 2e-4;
    std::vector<double> u(n), v(n, 0.0), phi(n, -0.5 * g);
    for (int a = 0; a < n; ++a) u[a] = g * lat.nodes.y0[a];
    BreakPass pass(lat, p.mesh, uniform_strain(lat, 0.9 * g / 2), StrainMeasure::principal);
    int horizontal = 0;
    for (int s = 0; s < lat.n_springs(); ++s) {
      const double Y = lat.nodes.y0[lat.springs.j[s]] - lat.nodes.y0[lat.springs.i[s]];
      if (std::abs(Y) > 1e-12) continue;
      ++horizontal;
      EXPECT_NEAR(pass.strain(lat, s, u.data(), v.data(), phi.data(), StrainMeasure::normal), 0.0,
                  1e-15);
      EXPECT_NEAR(pass.strain(lat, s, u.data(), v.data(), phi.data(), StrainMeasure::principal),
                  g / 2, 1e-3 * g);
    }
    EXPECT_GT(horizontal, 0);
    std::vector<BreakEvent> log;
    EXPECT_GE(pass.run(lat, u.data(), v.data(), phi.data(), 0, 1, log), horizontal);
    EXPECT_EQ(log[0].mode, BreakMode::principal);
    EXPECT_NE(break_log_csv(log).find("principal"), std::string::npos);
  }
}

// Shear with shortening: the principal value passes eps_t, but a shortened spring never breaks.
TEST(BreakPass, CompressionWithShearBreaksNothingEvenWithThePrincipalMeasure) {
  auto p = steel_plate(ElementModel::lsma, 0.1, 0.02, 10, 2);
  Lattice& lat = p.lattice;
  const int n = lat.n_nodes();
  const double g = 3e-3;
  std::vector<double> u(n), v(n, 0.0), phi(n, -0.5 * g);
  for (int a = 0; a < n; ++a) u[a] = -1e-3 * lat.nodes.x0[a] + g * lat.nodes.y0[a];
  BreakPass pass(lat, p.mesh, uniform_strain(lat, 1e-3), StrainMeasure::principal);
  std::vector<BreakEvent> log;
  pass.run(lat, u.data(), v.data(), phi.data(), 0, 1, log);
  int shortened_over = 0;
  for (int s = 0; s < lat.n_springs(); ++s) {
    const double en = pass.strain(lat, s, u.data(), v.data(), phi.data(), StrainMeasure::normal);
    const double e1 = pass.strain(lat, s, u.data(), v.data(), phi.data(), StrainMeasure::principal);
    if (en < 0 && e1 > 1e-3) ++shortened_over;
    if (en <= 0) {
      EXPECT_EQ(lat.springs.state[s], SpringState::intact) << s;
    }
  }
  EXPECT_GT(shortened_over, 0);  // the case is really there
}

TEST(BrokenSpringContact, PushesApartInCompressionOnlyWithTheGradientOfItsEnergy) {
  auto p = steel_plate(ElementModel::lsma, 0.02, 0.01, 2, 1);
  Lattice& lat = p.lattice;
  const int n = lat.n_nodes();
  const int s = 0, i = lat.springs.i[s], j = lat.springs.j[s];
  lat.springs.state[s] = SpringState::broken;
  BrokenSpringContact c;
  const double k = spring_frame_stiffness(lat, s).k_n;
  std::vector<double> u(n, 0.0), v(n, 0.0), fu(n, 0.0), fv(n, 0.0);
  c.add(lat, s, k, u.data(), v.data());  // released at rest: it touches again at L0
  ASSERT_GT(k, 0);
  const double X = lat.nodes.x0[j] - lat.nodes.x0[i], Y = lat.nodes.y0[j] - lat.nodes.y0[i];
  const double L0 = std::hypot(X, Y);
  // Opening: no force.
  u[j] = 0.1 * X;
  v[j] = 0.1 * Y;
  c.add_forces(lat, u.data(), v.data(), fu.data(), fv.data());
  EXPECT_EQ(c.active(), 0);
  EXPECT_EQ(fu[j], 0.0);
  // Closing by 1 % plus a sideways offset: force k (L0 - l) along the chord, equal and opposite.
  u[j] = -0.01 * X + 0.002 * Y;
  v[j] = -0.01 * Y - 0.002 * X;
  c.add_forces(lat, u.data(), v.data(), fu.data(), fv.data());
  EXPECT_EQ(c.active(), 1);
  const double cx = X + u[j], cy = Y + v[j], l = std::hypot(cx, cy);
  EXPECT_NEAR(fu[j], k * (L0 - l) * cx / l, 1e-9 * k * L0);
  EXPECT_NEAR(fv[j], k * (L0 - l) * cy / l, 1e-9 * k * L0);
  EXPECT_DOUBLE_EQ(fu[i], -fu[j]);
  EXPECT_DOUBLE_EQ(fv[i], -fv[j]);
  // Force = -dE/du_j by central differences of the energy.
  auto energy_at = [&](double du) {
    std::vector<double> uu = u, gx(n, 0.0), gy(n, 0.0);
    uu[j] += du;
    BrokenSpringContact cc;
    const std::vector<double> rest(n, 0.0);
    cc.add(lat, s, k, rest.data(), rest.data());
    cc.add_forces(lat, uu.data(), v.data(), gx.data(), gy.data());
    return cc.energy();
  };
  const double h = 1e-7 * L0;
  EXPECT_NEAR(fu[j], -(energy_at(h) - energy_at(-h)) / (2 * h), 1e-6 * std::abs(fu[j]));
  EXPECT_NEAR(c.energy(), 0.5 * k * (L0 - l) * (L0 - l), 1e-12 * c.energy());
}

// A spring released while compressed: its contact starts from the overlap it has, so the
// contact energy is zero at that moment (no energy from nothing), and the forces are minus
// the gradient of psi = 1/2 k (l_c - l)^2 in all four DOFs of its ends (central differences).
TEST(BrokenSpringContact, AReleasedCompressedSpringStartsAtZeroEnergyAndPushesOnlyBeyond) {
  auto p = steel_plate(ElementModel::lsma, 0.02, 0.01, 2, 1);
  Lattice& lat = p.lattice;
  const int n = lat.n_nodes();
  const int s = 1, i = lat.springs.i[s], j = lat.springs.j[s];
  lat.springs.state[s] = SpringState::broken;
  const double k = spring_frame_stiffness(lat, s).k_n;
  ASSERT_GT(k, 0);
  const double X = lat.nodes.x0[j] - lat.nodes.x0[i], Y = lat.nodes.y0[j] - lat.nodes.y0[i];
  const double L0 = std::hypot(X, Y);
  std::vector<double> u(n, 0.0), v(n, 0.0), fu(n, 0.0), fv(n, 0.0);
  u[j] = -0.02 * X;  // compressed by 2 % when it leaves the lattice
  v[j] = -0.02 * Y;
  BrokenSpringContact c;
  c.add(lat, s, k, u.data(), v.data());
  EXPECT_NEAR(c.contact_length(0), 0.98 * L0, 1e-15 * L0);
  c.add_forces(lat, u.data(), v.data(), fu.data(), fv.data());
  EXPECT_EQ(c.active(), 0);  // at the overlap it was released with: no force, no energy
  EXPECT_EQ(c.energy(), 0.0);
  EXPECT_EQ(c.energy_at(lat, u.data(), v.data()), 0.0);
  // Opening back towards L0: still nothing.
  u[j] = -0.01 * X;
  v[j] = -0.01 * Y;
  EXPECT_EQ(c.energy_at(lat, u.data(), v.data()), 0.0);
  // Closing further, with a sideways offset and both ends moved: forces = -grad psi.
  u[j] = -0.03 * X + 0.004 * Y;
  v[j] = -0.03 * Y - 0.004 * X;
  u[i] = 0.001 * X;
  v[i] = -0.002 * Y;
  std::fill(fu.begin(), fu.end(), 0.0);
  std::fill(fv.begin(), fv.end(), 0.0);
  c.add_forces(lat, u.data(), v.data(), fu.data(), fv.data());
  ASSERT_EQ(c.active(), 1);
  const double l = std::hypot(X + u[j] - u[i], Y + v[j] - v[i]);
  EXPECT_NEAR(c.energy(), 0.5 * k * (0.98 * L0 - l) * (0.98 * L0 - l), 1e-9 * c.energy());
  const double h = 1e-7 * L0;
  for (int node : {i, j})
    for (int dof = 0; dof < 2; ++dof) {
      std::vector<double>& x = dof == 0 ? u : v;
      const double keep = x[node];
      x[node] = keep + h;
      const double ep = c.energy_at(lat, u.data(), v.data());
      x[node] = keep - h;
      const double em = c.energy_at(lat, u.data(), v.data());
      x[node] = keep;
      const double f = (dof == 0 ? fu : fv)[node];
      EXPECT_NEAR(f, -(ep - em) / (2 * h), 1e-6 * k * L0) << "node " << node << " dof " << dof;
    }
}

// A bar pulled apart at high speed: springs break, the ledger's balance (now with the
// released energy) closes, and the outcome is the same on 1 and 2 threads.
struct PullResult {
  std::vector<BreakEvent> log;
  std::vector<double> u;
  EnergyLedger e;
  double max_external = 0;
};

PullResult pull_apart(ElementModel model, SpringForceModel forces, int threads, double weibull = 0,
                      double dt_factor = 0, StrainMeasure measure = StrainMeasure::normal) {
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto p = steel_plate(model, 0.1, 0.02, 50, 10);
  Lattice& lat = p.lattice;
  const FeModel& fe = p.fe;
  FractureOptions fo;
  fo.strength.critical_strain_by_region = {1e-3};
  fo.strength.weibull_modulus = weibull;
  fo.measure = measure;
  add_element_blocks(p.mesh, fe, lat);
  Fracture fracture(lat, p.mesh, fo);
  auto left = p.mesh.node_groups.at("left"), right = p.mesh.node_groups.at("right");
  std::vector<PrescribedMotion> motions = test::clamp(left);
  motions.push_back({PrescribedMotion::Kind::velocity, right, 0, 5.0, {}});  // 5 m/s
  DynamicsOptions o;
  o.forces = forces;
  o.frame = NodeFrame::phi;
  o.fracture = &fracture;
  if (dt_factor > 0) o.dt = dt_factor * stable_time_step(lat).dt_limit;
  ExplicitDynamics dyn(lat, {}, motions, o);
  PullResult r;
  const long steps = static_cast<long>(std::ceil(60e-6 / dyn.dt()));  // 0.3 mm: 3 e_t of the bar
  for (long k = 0; k < steps; ++k) {
    dyn.step();
    r.max_external = std::max(r.max_external, std::abs(dyn.energy().external_work));
  }
  r.log = fracture.log();
  r.u = lat.nodes.u;
  r.e = dyn.energy();
  omp_set_num_threads(threads_before);
  return r;
}

// Bit-identical breaking and motion on 1 and 2 threads (with a Weibull strength field).
TEST(FractureDynamics, ThreadCountDoesNotChangeTheOutcome) {
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    const auto one = pull_apart(model, SpringForceModel::linear, 1, 6.0);
    const auto two = pull_apart(model, SpringForceModel::linear, 2, 6.0);
    ASSERT_GT(one.log.size(), 10u);
    ASSERT_EQ(one.log.size(), two.log.size());
    for (std::size_t k = 0; k < one.log.size(); ++k) {
      EXPECT_EQ(one.log[k].spring, two.log[k].spring);
      EXPECT_EQ(one.log[k].step, two.log[k].step);
    }
    EXPECT_EQ(one.u, two.u);
  }
  // The construction fracture runs use: node-frame forces, and the principal measure.
  const auto one = pull_apart(ElementModel::lsma, SpringForceModel::node_frame, 1, 6.0, 0,
                              StrainMeasure::principal);
  const auto two = pull_apart(ElementModel::lsma, SpringForceModel::node_frame, 2, 6.0, 0,
                              StrainMeasure::principal);
  ASSERT_GT(one.log.size(), 10u);
  ASSERT_EQ(one.log.size(), two.log.size());
  EXPECT_EQ(one.u, two.u);
}

// The ledger with the released energy closes, and its error is the integrator's: second
// order in dt. (A freed fragment rings at the lattice's highest frequencies, where Beeman's
// energy error, O((omega dt)^2), is largest: near the stable limit the balance is off by a
// few per cent, at a quarter of it by a fraction of one; docs/fracture.md.)
TEST(FractureDynamics, BalanceWithTheReleasedEnergyClosesToSecondOrderInDt) {
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    const auto coarse = pull_apart(model, SpringForceModel::linear, 2, 0.0, 0.5);
    const auto fine = pull_apart(model, SpringForceModel::linear, 2, 0.0, 0.25);
    ASSERT_GT(fine.log.size(), 10u);
    EXPECT_GT(fine.e.fracture_dissipation, 0.1 * fine.e.external_work);
    EXPECT_LT(std::abs(fine.e.balance()), 0.01 * fine.max_external)
        << "fracture " << fine.e.fracture_dissipation << " external " << fine.e.external_work;
    EXPECT_GT(std::abs(coarse.e.balance()) / std::abs(fine.e.balance()), 3.0);
  }
}

TEST(FractureDynamics, NodeFrameForcesCloseTheBalanceToo) {
  const auto r = pull_apart(ElementModel::lsma, SpringForceModel::node_frame, 2, 0.0, 0.25);
  ASSERT_GT(r.log.size(), 10u);
  EXPECT_GT(r.e.fracture_dissipation, 0);
  EXPECT_LT(std::abs(r.e.balance()), 0.01 * r.max_external);
}

// Without the release of the triangles, the remaining springs would not conserve energy;
// with it, no released energy is negative: every triangle gives up 1/2 d^T K_e d >= 0.
// For every model, opt (node-frame form) included.
TEST(FractureDynamics, ReleasedTrianglesLeaveTheAssemblyOfTheIntactOnes) {
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    SCOPED_TRACE(to_string(model));
    auto p = steel_plate(model, 0.02, 0.01, 4, 2);
    Lattice& lat = p.lattice;
    const FeModel& fe = p.fe;
    FractureOptions fo;
    fo.strength.critical_strain_by_region = {1e-3};
    add_element_blocks(p.mesh, fe, lat);
    Fracture fracture(lat, p.mesh, fo);
    const int n = lat.n_nodes();
    // Stretch one spring alone past its threshold.
    std::vector<double> u(n, 0.0), v(n, 0.0), phi(n, 0.0);
    const int s0 = lat.n_springs() / 2, i0 = lat.springs.i[s0], j0 = lat.springs.j[s0];
    const double X = lat.nodes.x0[j0] - lat.nodes.x0[i0], Y = lat.nodes.y0[j0] - lat.nodes.y0[i0];
    u[j0] = 0.01 * X;
    v[j0] = 0.01 * Y;
    ASSERT_GE(fracture.break_pass(lat, u.data(), v.data(), phi.data(), 0, 1), 1);
    // Every broken spring, released ones included, resists interpenetration.
    EXPECT_EQ(fracture.contact().size(), static_cast<int>(fracture.log().size()));
    // Independent check: K of the triangles not released, assembled element by element,
    // times a random displacement equals the lattice's forces.
    TriMesh kept = p.mesh;
    kept.tri.clear();
    kept.tri_region.clear();
    for (int e = 0; e < p.mesh.n_tris(); ++e)
      if (!fracture.released_triangles()[e]) {
        kept.tri.push_back(p.mesh.tri[e]);
        kept.tri_region.push_back(p.mesh.tri_region[e]);
      }
    ASSERT_LT(kept.n_tris(), p.mesh.n_tris());
    const Eigen::SparseMatrix<double> K = assemble_fe_stiffness(kept, fe);
    const int nd = dofs_per_node(model);
    Eigen::VectorXd d = Eigen::VectorXd::Random(nd * n);
    std::vector<double> du(n), dv(n), dp(n, 0.0), fu(n), fv(n), fp(n);
    for (int a = 0; a < n; ++a) {
      du[a] = d[nd * a];
      dv[a] = d[nd * a + 1];
      if (nd == 3) dp[a] = d[nd * a + 2];
    }
    linear_spring_forces(lat, du.data(), dv.data(), dp.data(), fu.data(), fv.data(), fp.data());
    const Eigen::VectorXd f = -(K * d);
    double worst = 0;
    for (int a = 0; a < n; ++a) {
      worst = std::max({worst, std::abs(fu[a] - f[nd * a]), std::abs(fv[a] - f[nd * a + 1])});
      if (nd == 3) worst = std::max(worst, std::abs(fp[a] - f[nd * a + 2]));
    }
    EXPECT_LT(worst, 1e-9 * f.cwiseAbs().maxCoeff());
  }
}

// The Born model's springs are not sums of triangle blocks: nothing consistent to release.
TEST(FractureDynamics, BornModelIsRefused) {
  auto p = steel_plate(ElementModel::born, 0.02, 0.01, 4, 2);
  const FeModel& fe = p.fe;
  FractureOptions fo;
  fo.strength.critical_strain_by_region = {1e-3};
  EXPECT_THROW(add_element_blocks(p.mesh, fe, p.lattice), InputError);
  EXPECT_THROW(Fracture(p.lattice, p.mesh, fo), InternalError);  // the deck refuses it first
  // The same for a Born lattice made from a cst one directly (the rotation study's way).
  auto c = steel_plate(ElementModel::cst, 0.02, 0.01, 4, 2);
  const Lattice born = born_lattice(c.lattice);
  EXPECT_FALSE(born.springs_from_triangles);
  EXPECT_THROW(element_blocks(c.mesh, c.fe, born), InputError);
}

// A triangle's co-rotated frame would smear across a crack through it: refused.
TEST(FractureDynamics, ElementCorotationIsRefusedWithFracture) {
  auto p = steel_plate(ElementModel::lsma, 0.02, 0.01, 4, 2);
  const FeModel& fe = p.fe;
  FractureOptions fo;
  fo.strength.critical_strain_by_region = {1e-3};
  add_element_blocks(p.mesh, fe, p.lattice);
  Fracture fracture(p.lattice, p.mesh, fo);
  DynamicsOptions o;
  o.forces = SpringForceModel::element_corotated;
  o.fracture = &fracture;
  try {
    ExplicitDynamics dyn(p.lattice, {}, {}, o);
    FAIL() << "no error";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("not element co-rotation"), std::string::npos) << e.what();
  }
}

// Newton's third law after breakage. The internal forces of the intact lattice sum to zero
// (K's columns sum to zero). Dropping a spring alone leaves a net force, because its block is
// not symmetric (S_ji = S_ij^T != S_ij): the remaining springs no longer balance. Releasing
// its triangles keeps the sum at round-off.
TEST(FractureDynamics, ReleasingTrianglesKeepsTheInternalForcesBalanced) {
  for (bool release : {false, true}) {
    auto p = steel_plate(ElementModel::lsma, 0.02, 0.01, 4, 2);
    Lattice& lat = p.lattice;
    const FeModel& fe = p.fe;
    FractureOptions fo;
    fo.strength.critical_strain_by_region = {1e-3};
    fo.release_triangles = release;
    add_element_blocks(p.mesh, fe, lat);
    Fracture fracture(lat, p.mesh, fo);
    const int n = lat.n_nodes();
    std::vector<double> u(n, 0.0), v(n, 0.0), phi(n, 0.0);
    const int s0 = lat.n_springs() / 2, j0 = lat.springs.j[s0];
    u[j0] = 0.01 * (lat.nodes.x0[j0] - lat.nodes.x0[lat.springs.i[s0]]);
    v[j0] = 0.01 * (lat.nodes.y0[j0] - lat.nodes.y0[lat.springs.i[s0]]);
    ASSERT_GE(fracture.break_pass(lat, u.data(), v.data(), phi.data(), 0, 1), 1);
    // A random deformation of what is left; forces and their sum.
    std::srand(3);
    for (int a = 0; a < n; ++a) {
      u[a] = 1e-5 * (std::rand() / double(RAND_MAX) - 0.5);
      v[a] = 1e-5 * (std::rand() / double(RAND_MAX) - 0.5);
      phi[a] = 1e-3 * (std::rand() / double(RAND_MAX) - 0.5);
    }
    std::vector<double> fu(n), fv(n), fp(n);
    linear_spring_forces(lat, u.data(), v.data(), phi.data(), fu.data(), fv.data(), fp.data());
    double sx = 0, sy = 0, scale = 0;
    for (int a = 0; a < n; ++a) {
      sx += fu[a];
      sy += fv[a];
      scale = std::max({scale, std::abs(fu[a]), std::abs(fv[a])});
    }
    const double net = std::hypot(sx, sy) / scale;
    if (release) {
      EXPECT_LT(net, 1e-12);
    } else {
      EXPECT_GT(net, 1e-3);  // a net force of the order of the spring forces themselves
    }
  }
}

}  // namespace
}  // namespace lsma
