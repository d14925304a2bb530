// The runaway guard (run/run_guard.hpp): real dynamic runs of a small plate, checked at every
// step, never trip it (their energies stay within the work done, as energy conservation says);
// a NaN, an inf, a displacement of 2e3 body sizes or an energy of 1e7 W put into such a run's
// state trip it, naming the right point and quantity, and values just inside the limits do
// not.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "../dynamics/dynamics_test_util.hpp"
#include "lsma/run/run_guard.hpp"

namespace lsma {
namespace {

using test::clamp;
using test::steel_plate;

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double inf_value = std::numeric_limits<double>::infinity();

std::optional<GuardTrip> check(RunGuard& g, long step, const ExplicitDynamics& sim,
                               const Lattice& lat) {
  return g.check(step, sim.energy(), lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data(),
                 sim.velocity(0).data(), sim.velocity(1).data(), sim.velocity(2).data());
}

// Runs `steps` steps, checking every one; returns the largest (kinetic + elastic) / W seen.
double run_checked(ExplicitDynamics& sim, const Lattice& lat, RunGuard& g, int steps) {
  double worst = 0;
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) sim.step();
    const auto trip = check(g, k, sim, lat);
    EXPECT_FALSE(trip) << trip->message();
    if (trip) break;
    if (g.energy_scale() > 0) worst = std::max(worst, sim.energy().total() / g.energy_scale());
  }
  return worst;
}

// A bar clamped on the left, its right end pulled at 0.05 m/s and 50 N on each top point, both
// ramped on: the energy comes from the work of the loads and of the driven end.
struct PulledBar {
  std::vector<PrescribedMotion> motions;
  std::vector<TimedLoad> loads;
};
PulledBar pulled_bar(const Problem& p) {
  PulledBar b;
  b.motions = clamp(p.mesh.node_groups.at("left"));
  b.motions.push_back({PrescribedMotion::Kind::velocity, p.mesh.node_groups.at("right"), 0, 0.05,
                       TimeFunction::ramp(0.0, 2e-5)});
  TimedLoad load;
  for (int a : p.mesh.node_groups.at("top")) {
    load.node.push_back(a);
    load.fx.push_back(0.0);
    load.fy.push_back(50.0);
    load.moment.push_back(0.0);
  }
  load.fn = TimeFunction::ramp(0.0, 5e-5);
  b.loads.push_back(load);
  return b;
}

TEST(RunGuard, BodySizeIsTheDiagonalOfTheReferenceBoundingBox) {
  const auto p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
  const RunGuard g(p.lattice);
  EXPECT_DOUBLE_EQ(g.body_size(), std::hypot(0.5, 0.05));
  EXPECT_DOUBLE_EQ(g.displacement_limit(), 1e3 * std::hypot(0.5, 0.05));
}

// Loads and a driven end (W = the work), undamped (the lean form) and damped (the full state),
// lsma and cst (no rotations: phi and its velocity stay zero).
TEST(RunGuard, FiniteRunsWithLoadsAndADrivenEndNeverTrip) {
  for (const ElementModel model : {ElementModel::lsma, ElementModel::cst})
    for (const double damping : {0.0, 2000.0}) {
      SCOPED_TRACE(to_string(model) + ", mass_damping " + std::to_string(damping));
      auto p = steel_plate(model, 0.5, 0.05, 20, 2);
      const PulledBar bar = pulled_bar(p);
      DynamicsOptions o;
      o.mass_damping = damping;
      ExplicitDynamics sim(p.lattice, bar.loads, bar.motions, o);
      RunGuard g(p.lattice);
      const double worst = run_checked(sim, p.lattice, g, 1200);
      EXPECT_GT(g.energy_scale(), 0.0);
      // Energy is conserved or dissipated: the state's energy stays at the work done (to the
      // integrator's error), six orders of magnitude inside the guard's limit.
      EXPECT_LT(worst, 1.1);
    }
}

// Set in motion by an initial velocity field, no loads: W is the initial energy.
TEST(RunGuard, FiniteRunFromAnInitialVelocityNeverTrips) {
  auto p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
  ExplicitDynamics sim(p.lattice, {}, clamp(p.mesh.node_groups.at("left")), {});
  for (int a = 0; a < p.lattice.n_nodes(); ++a) sim.set_velocity(a, 1, 2.0 * p.lattice.nodes.x0[a]);
  RunGuard g(p.lattice);
  const double worst = run_checked(sim, p.lattice, g, 3000);
  EXPECT_DOUBLE_EQ(g.energy_scale(), sim.energy().initial_total);
  EXPECT_GT(g.energy_scale(), 0.0);
  EXPECT_LT(worst, 1.01);
}

// A free plate in uniform translation carries no spring force, so each DOF follows Beeman's
// damped step for a mode without stiffness, whose amplification per step is |z| < 1 while
// alpha dt < 3/5 and > 1 beyond (io/deck.hpp, max_damping_dt): at alpha dt = 0.59 the motion
// decays and nothing trips; at 0.65 (|z| = 1.08) the kinetic energy grows by 1.17 per step and
// the guard stops the run once the energy made passes 1e6 times the initial energy, after
// some 80 steps.
TEST(RunGuard, MassDampingBeyondThreeFifthsPerStepRunsAwayAndTrips) {
  for (const double c : {0.59, 0.65}) {
    SCOPED_TRACE("alpha dt = " + std::to_string(c));
    auto p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
    DynamicsOptions o;
    o.dt = 1e-7;
    o.mass_damping = c / o.dt;
    ExplicitDynamics sim(p.lattice, {}, {}, o);
    for (int a = 0; a < p.lattice.n_nodes(); ++a) sim.set_velocity(a, 0, 1.0);
    const double e0 = sim.energy().total();
    RunGuard g(p.lattice);
    std::optional<GuardTrip> trip;
    long k = 0;
    for (; k <= 2000 && !trip; ++k) {
      if (k > 0) sim.step();
      trip = check(g, k, sim, p.lattice);
    }
    if (c < 0.6) {
      EXPECT_FALSE(trip) << trip->message();
      EXPECT_LT(sim.energy().total(), 1e-6 * e0);
    } else {
      // The dissipation sums the growing alpha m v^2 of every step, some 9 times the kinetic
      // energy of the step: it passes the limit first.
      ASSERT_TRUE(trip);
      EXPECT_EQ(trip->quantity, "damping dissipation");
      EXPECT_DOUBLE_EQ(trip->limit, 1e6 * e0);
      EXPECT_GT(trip->step, 50);
      EXPECT_LT(trip->step, 150);
    }
  }
}

// The state of a pulled bar after 500 steps, as copies the tests can spoil.
struct State {
  Problem p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
  std::vector<double> u, v, phi, vu, vv, vphi;
  EnergyLedger e;
  std::unique_ptr<RunGuard> guard;
  State() {
    const PulledBar bar = pulled_bar(p);
    ExplicitDynamics sim(p.lattice, bar.loads, bar.motions, {});
    guard = std::make_unique<RunGuard>(p.lattice);
    for (int k = 0; k <= 500; ++k) {
      if (k > 0) sim.step();
      if (k % 10 == 0) {
        EXPECT_FALSE(check(*guard, k, sim, p.lattice));
      }
    }
    const NodeArrays& nd = p.lattice.nodes;
    u = nd.u, v = nd.v, phi = nd.phi;
    vu = sim.velocity(0), vv = sim.velocity(1), vphi = sim.velocity(2);
    e = sim.energy();
  }
  std::optional<GuardTrip> check_now() {
    return guard->check(510, e, u.data(), v.data(), phi.data(), vu.data(), vv.data(), vphi.data());
  }
};

TEST(RunGuard, TheUnspoiledStateDoesNotTrip) {
  State s;
  EXPECT_GT(s.guard->energy_scale(), 0.0);
  EXPECT_FALSE(s.check_now());
}

TEST(RunGuard, ANaNDisplacementTripsAtItsPoint) {
  State s;
  s.u[37] = nan_value;
  const auto trip = s.check_now();
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip->node, 37);
  EXPECT_EQ(trip->quantity, "u");
  EXPECT_TRUE(std::isnan(trip->value));
  EXPECT_EQ(trip->step, 510);
  EXPECT_DOUBLE_EQ(trip->time, s.e.time);
  EXPECT_DOUBLE_EQ(trip->x0, s.p.lattice.nodes.x0[37]);
  EXPECT_DOUBLE_EQ(trip->y0, s.p.lattice.nodes.y0[37]);
  const std::string m = trip->message();
  EXPECT_NE(m.find("step 510 (t = "), std::string::npos) << m;
  EXPECT_NE(m.find("u of point 37 at ("), std::string::npos) << m;
  EXPECT_NE(m.find("not finite"), std::string::npos) << m;
}

TEST(RunGuard, AnInfiniteVelocityOrRotationTripsAtItsPoint) {
  {
    State s;
    s.vv[12] = -inf_value;
    const auto trip = s.check_now();
    ASSERT_TRUE(trip);
    EXPECT_EQ(trip->node, 12);
    EXPECT_EQ(trip->quantity, "velocity of v");
    EXPECT_EQ(trip->value, -inf_value);
  }
  {
    State s;
    s.phi[5] = inf_value;
    s.vphi[40] = nan_value;  // a later point: the first bad point is the one reported
    const auto trip = s.check_now();
    ASSERT_TRUE(trip);
    EXPECT_EQ(trip->node, 5);
    EXPECT_EQ(trip->quantity, "phi");
  }
}

TEST(RunGuard, ADisplacementOfTwoThousandBodySizesTripsAndOneJustInsideDoesNot) {
  const double size = std::hypot(0.5, 0.05);
  {
    State s;
    s.v[50] = 0.999e3 * size;
    EXPECT_FALSE(s.check_now());
  }
  State s;
  s.v[50] = -2e3 * size;
  const auto trip = s.check_now();
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip->node, 50);
  EXPECT_EQ(trip->quantity, "v");
  EXPECT_DOUBLE_EQ(trip->value, -2e3 * size);
  EXPECT_DOUBLE_EQ(trip->limit, 1e3 * size);
  const std::string m = trip->message();
  EXPECT_NE(m.find("v of point 50 at ("), std::string::npos) << m;
  EXPECT_NE(m.find("beyond the limit"), std::string::npos) << m;
  EXPECT_NE(m.find("body's size"), std::string::npos) << m;
}

TEST(RunGuard, AnEnergyOfTenMillionTimesTheWorkTripsAndOneJustInsideDoesNot) {
  State s;
  const double w = std::max(std::abs(s.e.external_work), std::abs(s.e.initial_total));
  ASSERT_GT(w, 0.0);
  ASSERT_DOUBLE_EQ(s.guard->energy_scale(), w);
  s.e.kinetic_translational = 0.99e6 * w - s.e.kinetic_rotational - s.e.elastic;
  EXPECT_FALSE(s.check_now());
  s.e.kinetic_translational = 1e7 * w;
  const auto trip = s.check_now();
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip->node, -1);
  EXPECT_EQ(trip->quantity, "kinetic energy");
  EXPECT_DOUBLE_EQ(trip->limit, 1e6 * w);
  const std::string m = trip->message();
  EXPECT_NE(m.find("kinetic energy is "), std::string::npos) << m;
  EXPECT_NE(m.find("energy scale W"), std::string::npos) << m;
}

TEST(RunGuard, ANonFiniteLedgerTermTripsNamingIt) {
  State s;
  s.e.damping_dissipation = nan_value;
  const auto trip = s.check_now();
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip->node, -1);
  EXPECT_EQ(trip->quantity, "damping dissipation");
  EXPECT_NE(trip->message().find("not finite"), std::string::npos) << trip->message();
}

// W keeps the largest |work| of the rows: work that swings back does not lower the limit.
TEST(RunGuard, TheEnergyScaleIsTheLargestWorkSoFar) {
  State s;
  const double w = s.guard->energy_scale();
  s.e.external_work = 0.0;
  s.e.initial_total = 0.0;
  s.e.kinetic_translational = 0.5e6 * w;
  EXPECT_FALSE(s.check_now());
  EXPECT_DOUBLE_EQ(s.guard->energy_scale(), w);
}

// At rest and unloaded, W = 0: nothing to compare, nothing trips; nor does the first row of a
// ramped load, whose work is still 0 while the velocity is not.
TEST(RunGuard, NoEnergyTripWhileTheScaleIsZero) {
  const auto p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
  RunGuard g(p.lattice);
  const std::vector<double> zero(p.lattice.n_nodes(), 0.0);
  EnergyLedger e;
  EXPECT_FALSE(
      g.check(0, e, zero.data(), zero.data(), zero.data(), zero.data(), zero.data(), zero.data()));
  e.kinetic_translational = 1e-20;
  EXPECT_FALSE(g.check(1, e, zero.data(), zero.data(), nullptr, zero.data(), zero.data(), nullptr));
  EXPECT_EQ(g.energy_scale(), 0.0);
  e.elastic = inf_value;
  const auto trip =
      g.check(2, e, zero.data(), zero.data(), nullptr, zero.data(), zero.data(), nullptr);
  ASSERT_TRUE(trip);
  EXPECT_EQ(trip->quantity, "elastic energy");
}

}  // namespace
}  // namespace lsma
