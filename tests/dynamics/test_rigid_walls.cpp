// Rigid walls and platens in penalty contact (bc/rigid_wall.hpp): the penalty forces are minus
// the gradient of their potential, a block between two frictionless platens takes the
// uniaxial solution, the ledger closes with the walls' terms, Coulomb friction dissipates
// mu N slip, a free wall's impact keeps momentum and energy, the threads do not matter, and
// candidates split between ranks with an exchange give the whole walls' sums.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>

#include "../support/scenes.hpp"
#include "lsma/bc/rigid_wall.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/dynamics/ledger_check.hpp"
#include "lsma/run/dynamic_run.hpp"

namespace lsma {
namespace {

// A block [0, W] x [0, H] of one material (plane stress, thickness 1), nx x ny cells, and
// `more` (walls, loads, supports, analysis).
std::string block_deck(double E, double nu, double W, double H, int nx, int ny,
                       const std::string& more) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "[model]\nelement = \"lsma\"\nplane = \"stress\"\nthickness = 1.0\n"
                "[[material]]\nE = %.17g\nnu = %.17g\ndensity = 1000.0\n"
                "[mesh]\nkind = \"rectangle\"\nsize = [%.17g, %.17g]\ncells = [%d, %d]\n",
                E, nu, W, H, nx, ny);
  return buf + more;
}

struct WallRun {
  Problem p;
  RigidWalls walls;
  std::optional<ExplicitDynamics> sim;
  WallRun(const std::string& deck, double mass_damping) : p(test::scene(deck)), walls(p.walls) {
    DynamicsOptions o;
    o.mass_damping = mass_damping;
    o.dt_safety = 0.9;
    o.walls = &walls;
    sim.emplace(p.lattice, p.timed_loads, p.motions, o);
  }
};

// --- the penalty law -----------------------------------------------------------------------

// f = -grad psi at a point pressed into a tilted half-plane, normal and (in stick) tangential:
// central differences of the contact energy against the forces the walls add.
TEST(RigidWalls, PenaltyForcesAreMinusTheGradientOfTheContactEnergy) {
  for (double mu : {0.0, 0.5}) {
    Problem p = test::scene(block_deck(1e9, 0.25, 1.0, 1.0, 2, 2, ""));
    RigidWall w;
    w.name = "tilted";
    w.a = {0.0, -0.01};
    const double c = std::cos(0.3), s = std::sin(0.3);
    w.normal = {-s, c};
    w.stiffness = 2e9;
    w.friction = mu;
    const std::vector<int> corner = {0};  // the point (0, 0) alone
    ASSERT_EQ(assign_contact_points(w, p.mesh, &corner), 1);
    RigidWalls walls({w});
    walls.start(1e-6);
    const int n = p.mesh.n_nodes();
    std::vector<double> u(n, 0.0), v(n, 0.0), fu(n, 0.0), fv(n, 0.0);
    const int a = 0;  // the corner (0, 0): pushed into the wall by these displacements
    u[a] = 0.004;
    v[a] = -0.02;
    auto energy_at = [&](double du, double dv) {
      const double u0 = u[a], v0 = v[a];
      u[a] += du;
      v[a] += dv;
      std::fill(fu.begin(), fu.end(), 0.0);
      std::fill(fv.begin(), fv.end(), 0.0);
      walls.add_forces(p.lattice, u.data(), v.data(), fu.data(), fv.data());
      u[a] = u0;
      v[a] = v0;
      return walls.energies().contact;
    };
    // First touch, then a committed anchor and a tangential offset within the stick limit.
    energy_at(0, 0);
    walls.commit();
    u[a] += 1e-5 * c;  // along the wall's face (its tangent is (-c, -s)), within the stick limit
    v[a] += 1e-5 * s;
    const double psi = energy_at(0, 0);
    const double fx = fu[a], fy = fv[a];
    ASSERT_GT(psi, 0.0);
    const double h = 1e-9;
    const double gx = (energy_at(h, 0) - energy_at(-h, 0)) / (2 * h);
    const double gy = (energy_at(0, h) - energy_at(0, -h)) / (2 * h);
    const double scale = std::hypot(fx, fy);
    EXPECT_NEAR(fx, -gx, 1e-6 * scale) << "mu " << mu;
    EXPECT_NEAR(fy, -gy, 1e-6 * scale) << "mu " << mu;
    // Newton's third law: the wall takes minus the force on its points.
    energy_at(0, 0);
    EXPECT_DOUBLE_EQ(walls.force_on_body(0)[0], fx);
    EXPECT_DOUBLE_EQ(walls.force_on_body(0)[1], fy);
    // With friction the tangential spring carries a force along the tangent.
    const double ft = fx * (-c) + fy * (-s);
    if (mu > 0)
      EXPECT_GT(std::abs(ft), 1e-4 * scale);
    else
      EXPECT_LT(std::abs(ft), 1e-12 * scale);
  }
}

// --- a block between two frictionless platens ----------------------------------------------

constexpr double E = 1e9, nu = 0.25, W = 1.0, H = 1.0, delta = 1e-3;
constexpr int cells = 10;

// The top platen is pushed down by delta, the bottom wall is held; u is pinned at
// the bottom's middle point only (the frictionless walls leave x free). Damped to rest.
std::string platens_deck(const std::string& element = "lsma") {
  std::string deck =
      block_deck(E, nu, W, H, cells, cells,
                 "[sets.pin]\nnearest = [0.5, 0.0]\n"
                 "[[support]]\nset = \"pin\"\nfix = [\"u\"]\n"
                 "[[wall]]\nname = \"bottom\"\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n"
                 "[[wall]]\nname = \"top\"\npoint = [0.0, 1.0]\nnormal = [0.0, -1.0]\n"
                 "kind = \"velocity\"\nvalue = [0.0, -0.1]\n"
                 "time = { kind = \"table\", times = [0.0, 0.01, 0.02], "
                 "values = [0.0, 1.0, 0.0] }\n"
                 "[analysis]\ntype = \"dynamic\"\nend_time = 0.06\n");
  const std::string lsma = "element = \"lsma\"";
  return deck.replace(deck.find(lsma), lsma.size(), "element = \"" + element + "\"");
}

// The platen's velocity: a triangle of peak 0.1 m/s over 20 ms (smooth start: the platen
// does not hit the block), delta = 0.1 * 0.01 = 1 mm in all.
double platen_velocity(double t) {
  return t < 0.01 ? -10.0 * t : t < 0.02 ? -10.0 * (0.02 - t) : 0.0;
}

// The lowest mode of the 1 m block has a period of about 4 H / c = 4 ms (c = 1000 m/s):
// alpha = 2000 1/s damps it at about a quarter of critical, e^-40 of its amplitude left after
// the 40 ms hold; the ramp (20 ms) is slow beside it.
constexpr double alpha = 2000.0;

// The uniaxial state of the block. cst: uniform strain is its exact solution under the
// penalty's point forces, which are the consistent load of a uniform pressure (half at the
// corners: the tributary lengths); only the damped transient and round-off remain (1e-4).
// lsma: Allman's uniform-stress state needs nodal moments q h^2 / 12 at the loaded faces'
// corners, which a frictionless rigid platen cannot exert: the corners turn (phi ~ 3 eps)
// and the stress is uniaxial away from them only; the reaction is then E eps A within
// 2 % (eps from the mid-column) and the lateral displacement at mid-height within 3 % at
// h = W / 10 (measured: 1.4 % and 2.2 %).
void check_uniaxial(const std::string& element, double tol_reaction, double tol_lateral,
                    bool whole_block) {
  WallRun r(platens_deck(element), alpha);
  ExplicitDynamics& sim = *r.sim;
  LedgerCheck check;  // at the rows of timeseries.csv: every 10 steps
  check.observe(sim.energy());
  const long steps = static_cast<long>(std::ceil(0.06 / sim.dt()));
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k % 10 == 0) check.observe(sim.energy());
  }
  const auto& nd = r.p.lattice.nodes;
  const TriMesh& mesh = r.p.mesh;
  const double h = W / cells;
  // The strain: from the faces' mean v over the whole block (cst), or between the rows at
  // y = 0.3 and 0.7 on the middle column (lsma, away from the corners).
  double eps = 0;
  if (whole_block) {
    const auto& top = mesh.node_groups.at("top");
    const auto& bottom = mesh.node_groups.at("bottom");
    double v_top = 0, v_bottom = 0;
    for (int a : top) v_top += nd.v[a] / top.size();
    for (int a : bottom) v_bottom += nd.v[a] / bottom.size();
    eps = (v_bottom - v_top) / H;
    // The closed form with the two penalty layers in series: each face penetrates by
    // g = sigma t / k_line = eps h / 10 (k_line = 10 E t / h), so delta = eps (H + 2 h / 10).
    EXPECT_NEAR(eps, delta / (H + 0.2 * h), 1e-4 * eps);
  } else {
    const int lo = 3 * (cells + 1) + cells / 2, hi = 7 * (cells + 1) + cells / 2;
    ASSERT_NEAR(mesh.y[lo], 0.3, 1e-12);
    ASSERT_NEAR(mesh.y[hi], 0.7, 1e-12);
    ASSERT_NEAR(mesh.x[lo], 0.5, 1e-12);
    eps = (nd.v[lo] - nd.v[hi]) / (mesh.y[hi] - mesh.y[lo]);
  }
  // Uniaxial stress sigma_yy = E eps (plane stress): the reactions on the two faces.
  const double R_bottom = r.walls.force_on_body(0)[1], R_top = r.walls.force_on_body(1)[1];
  const double expected = E * eps * W * 1.0;
  // Lateral expansion u = nu eps (x - 0.5) about the pinned middle (compression: eps > 0
  // shortens, the sides move out): at every point (cst) or along the row y = 0.5 (lsma).
  double worst = 0;
  for (int a = 0; a < mesh.n_nodes(); ++a)
    if (whole_block || std::abs(mesh.y[a] - 0.5) < 1e-12)
      worst = std::max(worst, std::abs(nd.u[a] - nu * eps * (mesh.x[a] - 0.5)));
  std::printf(
      "platens (%s): eps %.6e (delta / (H + h / 5) %.6e), R_bottom %.6e, R_top %.6e, "
      "E eps A %.6e, lateral error %.2e of nu eps W / 2\n",
      element.c_str(), eps, delta / (H + 0.2 * h), R_bottom, R_top, expected,
      worst / (nu * eps * 0.5));
  EXPECT_NEAR(R_bottom, expected, tol_reaction * expected);
  EXPECT_NEAR(R_top, -expected, tol_reaction * expected);
  EXPECT_NEAR(R_bottom + R_top, 0.0, 1e-6 * expected);  // the two platens balance
  EXPECT_EQ(r.walls.in_contact(0), cells + 1);
  EXPECT_EQ(r.walls.in_contact(1), cells + 1);
  EXPECT_LT(worst, tol_lateral * nu * eps * 0.5);
  // The ledger's invariants over the whole run, the walls' terms among them.
  EXPECT_TRUE(check.ok()) << check.violations_text();
}

TEST(RigidWalls, BlockBetweenFrictionlessPlatensIsInUniaxialStressCst) {
  check_uniaxial("cst", 1e-4, 1e-4, true);
}

TEST(RigidWalls, BlockBetweenFrictionlessPlatensIsInUniaxialStressLsma) {
  check_uniaxial("lsma", 0.02, 0.03, false);
}

// The ledger closes within 1 % at every step from the tenth on (the first row of
// timeseries.csv after t = 0; at the first steps the balance holds Beeman's start error, the
// velocity (2 a_1 + 5 a_0 - a_-1) dt / 6 of points that have not yet moved, about k dt^2 / 9m
// of the first step's contact energy: 3e-8 J against a work of 2e-7 J after one step, 1e-6 J
// against 4e-4 J after ten), and the platen's work is the integral of its
// reaction times its prescribed velocity (platen_velocity, closed form at the steps'
// midpoints) against the ledger's trapezoid in the wall's positions.
TEST(RigidWalls, LedgerClosesAndContactWorkIsTheIntegralOfForceTimesVelocity) {
  WallRun r(platens_deck(), alpha);
  ExplicitDynamics& sim = *r.sim;
  const double dt = sim.dt();
  double integral = 0, worst = 0, f_prev = r.walls.force_on_body(1)[1];
  const long steps = static_cast<long>(std::ceil(0.06 / dt));
  for (long k = 0; k < steps; ++k) {
    const double t_mid = sim.time() + 0.5 * dt;
    sim.step();
    const double f = r.walls.force_on_body(1)[1];
    const double v_wall = platen_velocity(t_mid);
    integral += 0.5 * (f_prev + f) * v_wall * dt;
    f_prev = f;
    const EnergyLedger e = sim.energy();
    if (k + 1 >= 10) worst = std::max(worst, std::abs(e.balance()) / e.external_work);
  }
  const EnergyLedger e = sim.energy();
  std::printf(
      "platens: wall work %.6e J, integral f v dt %.6e J, contact %.3e J, elastic %.6e J, "
      "damping %.6e J, worst |balance| %.2e of the work\n",
      e.wall_work, integral, e.contact_energy, e.elastic, e.damping_dissipation, worst);
  EXPECT_GT(e.wall_work, 0.0);
  EXPECT_NEAR(e.wall_work, integral, 1e-3 * integral);
  EXPECT_EQ(e.external_work, e.wall_work);  // no loads: the walls' is all the work
  EXPECT_LT(worst, 0.01);
  // At rest: the work went into the block, the penalty layers and the damping.
  EXPECT_LT(e.kinetic_translational + e.kinetic_rotational, 1e-6 * e.wall_work);
  // The penalty layers hold their share of the elastic energy: 2 (h / 10) / (H + 2 h / 10).
  const double h = W / cells;
  EXPECT_NEAR(e.contact_energy / (e.elastic + e.contact_energy), 0.2 * h / (H + 0.2 * h), 1e-3);
}

// --- Coulomb friction ------------------------------------------------------------------------

// A block (nu = 0: no lateral expansion under the pressure) pressed onto a frictional floor
// by a top traction p, at rest after 5 ms; then the floor slides in x at 1 m/s. The block is
// dragged by mu N at the slipping points and held back by its damping: friction dissipates
// mu N times the slip (the floor's travel minus the block's), and never decreases.
TEST(RigidWalls, FrictionDissipatesMuTimesNormalForceTimesSlip) {
  const double p_top = 1e6, mu = 0.3, Wb = 0.2, Hb = 0.1;
  const std::string deck = block_deck(
      1e9, 0.0, Wb, Hb, 8, 4,
      "[[load]]\nset = \"top\"\ntype = \"traction\"\nty = -1e6\n"
      "time = { kind = \"ramp\", t0 = 0.0, t1 = 1e-3 }\n"
      "[[wall]]\nname = \"floor\"\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\nfriction = 0.3\n"
      "kind = \"velocity\"\nvalue = [1.0, 0.0]\n"
      "time = { kind = \"table\", times = [0.0, 5e-3, 5.1e-3], values = [0.0, 0.0, 1.0] }\n"
      "[analysis]\ntype = \"dynamic\"\nend_time = 0.01\n");
  WallRun r(deck, 1e4);
  ExplicitDynamics& sim = *r.sim;
  const auto& bottom = r.p.mesh.node_groups.at("bottom");
  const auto& nd = r.p.lattice.nodes;
  auto mean_u = [&]() {
    double s = 0;
    for (int a : bottom) s += nd.u[a] / bottom.size();
    return s;
  };
  double last = 0, d_start = 0, u_start = 0, x_start = 0;
  bool decreasing = false;
  while (sim.time() < 0.01 - 1e-12) {
    sim.step();
    const double d = sim.energy().friction_dissipation;
    decreasing = decreasing || d < last;
    last = d;
    if (sim.time() <= 5e-3) {
      d_start = d;
      u_start = mean_u();
      x_start = r.walls.displacement(0)[0];
    }
  }
  const double N = p_top * Wb * 1.0;
  const double slip = (r.walls.displacement(0)[0] - x_start) - (mean_u() - u_start);
  const double dissipated = sim.energy().friction_dissipation - d_start;
  std::printf(
      "friction: N %.4e N (reaction %.4e), slip %.4e m, dissipated %.6e J, mu N slip "
      "%.6e J, before sliding %.3e J\n",
      N, r.walls.force_on_body(0)[1], slip, dissipated, mu * N * slip, d_start);
  EXPECT_FALSE(decreasing);
  EXPECT_GT(slip, 1e-3);
  EXPECT_NEAR(dissipated, mu * N * slip, 0.01 * mu * N * slip);
  // The friction force on the body: mu N along the floor's motion, while it slides.
  EXPECT_NEAR(r.walls.force_on_body(0)[0], mu * N, 0.01 * mu * N);
  EXPECT_NEAR(r.walls.force_on_body(0)[1], N, 0.01 * N);
  const EnergyLedger e = sim.energy();
  EXPECT_LT(std::abs(e.balance()), 0.01 * e.external_work);
}

// --- a free wall -----------------------------------------------------------------------------

// A free wall of a tenth of the block's mass flies at 1 m/s into a free block, frictionless
// and undamped: momentum is kept exactly (the contact forces are equal and opposite, and
// Beeman's update is linear in the forces); the impact is elastic: once the wall has left
// the block, the wall's and the block's energies add up to the wall's initial kinetic energy.
TEST(RigidWalls, FreeWallImpactKeepsMomentumAndEnergy) {
  const double M = 0.1 * 1000.0 * 0.1 * 0.1, V = 1.0;
  char wall[256];
  std::snprintf(wall, sizeof wall,
                "[[wall]]\nname = \"hammer\"\npoint = [-1e-4, 0.0]\nnormal = [1.0, 0.0]\n"
                "mass = %.17g\ninitial_velocity = [1.0, 0.0]\n"
                "[analysis]\ntype = \"dynamic\"\nend_time = 1e-3\n",
                M);
  WallRun r(block_deck(1e9, 0.25, 0.1, 0.1, 6, 6, wall), 0.0);
  ExplicitDynamics& sim = *r.sim;
  const auto& nd = r.p.lattice.nodes;
  auto momentum = [&]() {
    double px = M * r.walls.velocity(0)[0], py = M * r.walls.velocity(0)[1];
    const auto& vx = sim.velocity(0);
    const auto& vy = sim.velocity(1);
    for (int a = 0; a < r.p.mesh.n_nodes(); ++a) {
      px += nd.mass[a] * vx[a];
      py += nd.mass[a] * vy[a];
    }
    return std::array<double, 2>{px, py};
  };
  const double e0 = 0.5 * M * V * V;
  bool touched = false, left = false;
  double worst_p = 0;
  for (int k = 0; k < 20000 && !left; ++k) {
    sim.step();
    const auto pm = momentum();
    worst_p = std::max({worst_p, std::abs(pm[0] - M * V), std::abs(pm[1])});
    touched = touched || r.walls.in_contact(0) > 0;
    left = touched && r.walls.in_contact(0) == 0;
  }
  ASSERT_TRUE(left) << "the wall did not leave the block";
  const EnergyLedger e = sim.energy();
  std::printf(
      "impact: wall velocity %.4f m/s after, |dp| %.2e of M V, energy %.6e of E0 "
      "(wall %.4f, block kinetic %.4f, elastic %.4f), t %.3e s\n",
      r.walls.velocity(0)[0], worst_p / (M * V), e.total() / e0, e.wall_kinetic / e0,
      (e.kinetic_translational + e.kinetic_rotational) / e0, e.elastic / e0, e.time);
  EXPECT_LT(worst_p, 1e-12 * M * V);
  EXPECT_EQ(e.contact_energy, 0.0);
  EXPECT_NEAR(e.total(), e0, 0.01 * e0);
  EXPECT_NEAR(e.initial_total, e0, 1e-12 * e0);
}

// --- threads ---------------------------------------------------------------------------------

TEST(RigidWalls, ResultsAreBitIdenticalForOneAndTwoThreads) {
  std::vector<std::vector<double>> results;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    WallRun r(platens_deck(), alpha);
    for (int k = 0; k < 300; ++k) r.sim->step();
    std::vector<double> x = r.p.lattice.nodes.u;
    x.insert(x.end(), r.p.lattice.nodes.v.begin(), r.p.lattice.nodes.v.end());
    const EnergyLedger e = r.sim->energy();
    for (double t : {e.total(), e.contact_energy, e.wall_work, e.damping_dissipation,
                     r.walls.force_on_body(0)[1], r.walls.force_on_body(1)[1]})
      x.push_back(t);
    results.push_back(x);
  }
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(results[0].size(), results[1].size());
  EXPECT_EQ(std::memcmp(results[0].data(), results[1].data(), results[0].size() * sizeof(double)),
            0);
}

// --- candidates split between ranks ----------------------------------------------------------

// A distributed run's walls (bc/rigid_wall.hpp, "Distributed"), without MPI: two copies of
// the walls each hold half of every wall's candidates (alternately) and take the other half's
// trials from an exchange; along a run of the platens with friction, each copy's walls have
// the whole walls' forces, contact counts and energies bit for bit, and the two copies' forces
// on the points add up to the whole walls' forces.
TEST(RigidWalls, CandidatesSplitWithAnExchangeGiveTheWholeWallsSums) {
  std::string deck = platens_deck();
  for (const std::string name : {"name = \"bottom\"\n", "name = \"top\"\n"})
    deck.replace(deck.find(name), name.size(), name + "friction = 0.3\n");
  WallRun r(deck, alpha);
  const Lattice& lat = r.p.lattice;
  const int n = lat.n_nodes();
  // The whole walls, recording the trials of every candidate as their exchange sees them.
  std::vector<double> whole_trials;
  RigidWalls whole(r.p.walls);
  whole.set_exchange([&](std::vector<double>& t) { whole_trials = t; });
  // The halves: candidate i of every wall held by half i % 2.
  std::array<std::optional<RigidWalls>, 2> half;
  std::array<std::vector<std::vector<char>>, 2> held;  // per half, wall, candidate
  for (int h = 0; h < 2; ++h) {
    std::vector<RigidWall> walls = r.p.walls;
    for (RigidWall& w : walls) {
      held[h].emplace_back();
      for (std::size_t i = 0; i < w.nodes.size(); ++i) {
        w.local.push_back(static_cast<int>(i % 2) == h ? w.nodes[i] : -1);
        held[h].back().push_back(static_cast<int>(i % 2) == h);
      }
    }
    half[h].emplace(std::move(walls));
    half[h]->set_exchange([&, h](std::vector<double>& t) {
      ASSERT_EQ(t.size(), whole_trials.size());
      std::size_t f = 0;
      for (const auto& wall : held[h])
        for (char mine : wall) {
          for (int c = 0; c < RigidWalls::trial_values; ++c) {
            const std::size_t at = RigidWalls::trial_values * f + c;
            if (mine)  // what this half formed is what the whole formed
              EXPECT_EQ(t[at], whole_trials[at]) << "candidate " << f << ", value " << c;
            else
              t[at] = whole_trials[at];
          }
          ++f;
        }
    });
  }
  std::array<RigidWalls*, 3> all = {&whole, &*half[0], &*half[1]};
  std::array<std::vector<double>, 6> f;  // fu, fv of the whole and the two halves
  auto contact = [&] {
    for (int c = 0; c < 3; ++c) {
      f[2 * c].assign(n, 0.0);
      f[2 * c + 1].assign(n, 0.0);
      all[c]->add_forces(lat, lat.nodes.u.data(), lat.nodes.v.data(), f[2 * c].data(),
                         f[2 * c + 1].data());
      all[c]->commit();
    }
  };
  for (RigidWalls* w : all) w->start(r.sim->dt());
  contact();
  int touching = 0;
  for (int k = 0; k < 600; ++k) {
    r.sim->step();
    for (RigidWalls* w : all) w->move(r.sim->time());
    contact();
    for (int h = 1; h <= 2; ++h) {
      for (int w = 0; w < whole.size(); ++w) {
        ASSERT_EQ(all[h]->force_on_body(w), whole.force_on_body(w)) << "step " << k;
        ASSERT_EQ(all[h]->in_contact(w), whole.in_contact(w));
      }
      const WallEnergies a = all[h]->energies(), b = whole.energies();
      ASSERT_EQ(a.contact, b.contact);
      ASSERT_EQ(a.friction, b.friction);
      ASSERT_EQ(a.work, b.work);
    }
    for (int a = 0; a < n; ++a)
      for (int d = 0; d < 2; ++d) ASSERT_EQ(f[2 + d][a] + f[4 + d][a], f[d][a]);
    // The whole walls follow the run's own (the same positions, the same protocol).
    for (int w = 0; w < whole.size(); ++w)
      ASSERT_EQ(whole.force_on_body(w), r.walls.force_on_body(w));
    touching = std::max(touching, whole.in_contact(1));
  }
  EXPECT_GT(touching, 0) << "the top platen never touched the block";
  EXPECT_GT(whole.energies().friction, 0.0) << "nothing slipped";
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

// Through `lsma run`'s pipeline: the wall probes read the walls' forces and displacements, the
// two platens' reactions balance, and the ledger's check (with the walls' invariants) holds.
TEST(RigidWalls, RunPipelineProbesTheWalls) {
  const std::string deck =
      platens_deck("cst") +
      "[[probe]]\nname = \"R_top\"\nwall = \"top\"\nquantity = \"reaction_y\"\n"
      "[[probe]]\nname = \"R_bottom\"\nwall = \"bottom\"\n"
      "quantity = \"reaction_y\"\n"
      "[[probe]]\nname = \"top_v\"\nwall = \"top\"\nquantity = \"v\"\n";
  std::string damped = deck;
  damped.replace(damped.find("end_time = 0.06\n"), 16, "end_time = 0.06\nmass_damping = 2000.0\n");
  Problem p = test::scene(damped);
  const DynamicRunResult r = run_dynamic(p, "", {});
  ASSERT_EQ(r.probes.size(), 3u);
  const double h = W / cells, eps = delta / (H + 0.2 * h);
  EXPECT_NEAR(r.probes[0].value, -E * eps * W, 1e-4 * E * eps * W);
  EXPECT_NEAR(r.probes[1].value, E * eps * W, 1e-4 * E * eps * W);
  EXPECT_NEAR(r.probes[2].value, -delta, 1e-12);
  EXPECT_TRUE(r.ledger_check.ok()) << r.ledger_check.violations_text();
}

}  // namespace
}  // namespace lsma
