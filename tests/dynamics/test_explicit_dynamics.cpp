#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "dynamics_test_util.hpp"
#include "lsma/core/error.hpp"
#include "lsma/dynamics/dynamic_relaxation.hpp"
#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/statics/static_solver.hpp"

namespace lsma {
namespace {

using test::clamp;
using test::steel_plate;

// Dense M^-1/2 K M^-1/2 of the free DOFs of a small lattice, from the lattice stiffness.
struct FreeModes {
  std::vector<int> dofs;  // global index 3a + k of each free DOF
  Eigen::VectorXd omega2;
  Eigen::MatrixXd shapes;  // columns: mass-normalised-free shapes in the free DOFs (x = M^-1/2 y)
};

FreeModes free_modes(const Lattice& lat, const std::vector<int>& clamped) {
  const int nd = lat.dofs_per_node;
  const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_lattice_stiffness(lat));
  std::vector<char> fixed(lat.n_nodes(), 0);
  for (int a : clamped) fixed[a] = 1;
  FreeModes fm;
  std::vector<int> local;
  for (int a = 0; a < lat.n_nodes(); ++a)
    for (int k = 0; k < nd; ++k)
      if (!fixed[a]) {
        fm.dofs.push_back(3 * a + k);
        local.push_back(nd * a + k);
      }
  const int f = static_cast<int>(local.size());
  Eigen::MatrixXd A(f, f);
  Eigen::VectorXd minv_sqrt(f);
  for (int r = 0; r < f; ++r) {
    const int a = fm.dofs[r] / 3, k = fm.dofs[r] % 3;
    minv_sqrt[r] = 1.0 / std::sqrt(k < 2 ? lat.nodes.mass[a] : lat.nodes.inertia[a]);
  }
  for (int r = 0; r < f; ++r)
    for (int c = 0; c < f; ++c) A(r, c) = minv_sqrt[r] * K(local[r], local[c]) * minv_sqrt[c];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  fm.omega2 = es.eigenvalues();
  fm.shapes = minv_sqrt.asDiagonal() * es.eigenvectors();
  return fm;
}

double* dof_ptr(Lattice& lat, int g) {
  double* x[3] = {lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data()};
  return &x[g % 3][g / 3];
}

TEST(StableTimeStep, GershgorinBoundsTheLargestEigenvalueFromAbove) {
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    auto p = steel_plate(model, 0.4, 0.1, 8, 2);
    const FreeModes fm = free_modes(p.lattice, {});
    const TimeStepBound b = stable_time_step(p.lattice);
    const double lambda_max = fm.omega2.maxCoeff();
    EXPECT_GE(b.lambda_bound, lambda_max * (1 - 1e-12)) << to_string(model);
    EXPECT_LT(b.lambda_bound, 4.0 * lambda_max) << to_string(model);  // and is not useless
  }
}

TEST(StableTimeStep, TimeStepAboveTheLimitIsRefusedWithTheLimitInTheMessage) {
  auto p = steel_plate(ElementModel::lsma, 0.4, 0.1, 8, 2);
  const double limit = stable_time_step(p.lattice).dt_limit;
  DynamicsOptions o;
  o.dt = 1.01 * limit;
  try {
    ExplicitDynamics sim(p.lattice, {}, {}, o);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", limit);
    EXPECT_NE(std::string(e.what()).find(buf), std::string::npos) << e.what();
  }
}

// Free vibration released from a smooth static deflection: Beeman keeps the total energy.
TEST(ExplicitDynamics, UndampedFreeVibrationConservesEnergyOverOneHundredThousandSteps) {
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    auto p = steel_plate(model, 0.5, 0.05, 20, 2);
    BoundaryConditions bc(p.mesh.n_nodes());
    for (int d = 0; d < 3; ++d) add_support(bc, p.mesh.node_groups.at("left"), d, 0.0);
    add_total_load(bc, p.mesh.node_groups.at("top"), 0.0, 1e3, 0.0);
    const StaticSolution s = solve_static(p.lattice, bc);
    p.lattice.nodes.u = s.u;
    p.lattice.nodes.v = s.v;
    p.lattice.nodes.phi = s.phi;
    ExplicitDynamics sim(p.lattice, {}, clamp(p.mesh.node_groups.at("left")), {});
    const double e0 = sim.energy().total();
    double worst = 0;
    for (int k = 0; k < 100000; ++k) {
      sim.step();
      if (k % 97 == 0) worst = std::max(worst, std::abs(sim.energy().balance()) / e0);
    }
    EXPECT_LT(worst, 1e-5) << to_string(model);
    std::printf("%s: worst |balance| / E0 over 1e5 steps %.2e\n", to_string(model).c_str(), worst);
    EXPECT_GT(sim.time(),
              20 * 2 * M_PI /
                  std::sqrt(free_modes(p.lattice, p.mesh.node_groups.at("left")).omega2.minCoeff()))
        << "run should span many periods of the fundamental mode";
  }
}

// Known solution: released from a mode shape at rest, x(t) = shape cos(omega t). The error
// is compared at t = 2.25 periods, where the phase error shows fully (at whole periods its
// first-order effect vanishes). Halving dt divides it by four: second-order accuracy.
TEST(ExplicitDynamics, HalvingTheTimeStepShowsSecondOrderAccuracy) {
  auto p = steel_plate(ElementModel::lsma, 0.3, 0.06, 5, 2);
  const auto& left = p.mesh.node_groups.at("left");
  const FreeModes fm = free_modes(p.lattice, left);
  const int mode = 1;
  const double omega = std::sqrt(fm.omega2[mode]);
  const double T = 2 * M_PI / omega;
  const Eigen::VectorXd shape =
      1e-4 * fm.shapes.col(mode) / fm.shapes.col(mode).cwiseAbs().maxCoeff();
  std::vector<double> errors;
  for (int steps : {400, 800, 1600}) {
    Lattice lat = p.lattice;
    for (std::size_t r = 0; r < fm.dofs.size(); ++r) *dof_ptr(lat, fm.dofs[r]) = shape[r];
    DynamicsOptions o;
    o.dt = 2.25 * T / steps;
    ExplicitDynamics sim(lat, {}, clamp(left), o);
    for (int k = 0; k < steps; ++k) sim.step();
    double err = 0;
    for (std::size_t r = 0; r < fm.dofs.size(); ++r)
      err = std::max(err,
                     std::abs(*dof_ptr(lat, fm.dofs[r]) - shape[r] * std::cos(omega * sim.time())));
    errors.push_back(err);
  }
  const double order1 = std::log2(errors[0] / errors[1]), order2 = std::log2(errors[1] / errors[2]);
  std::printf("observed order %.3f, %.3f\n", order1, order2);
  EXPECT_NEAR(order1, 2.0, 0.1);
  EXPECT_NEAR(order2, 2.0, 0.1);
}

// Released from a smooth static deflection with mass-proportional damping: the energy
// decays, and kinetic + elastic + dissipated stays equal to the initial energy.
TEST(ExplicitDynamics, DampedVibrationLosesEnergyAndTheLedgerBalances) {
  auto p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
  const auto& left = p.mesh.node_groups.at("left");
  BoundaryConditions bc(p.mesh.n_nodes());
  for (int d = 0; d < 3; ++d) add_support(bc, left, d, 0.0);
  add_total_load(bc, p.mesh.node_groups.at("top"), 0.0, 1e3, 0.0);
  const StaticSolution s = solve_static(p.lattice, bc);
  p.lattice.nodes.u = s.u;
  p.lattice.nodes.v = s.v;
  p.lattice.nodes.phi = s.phi;
  DynamicsOptions o;
  o.mass_damping = 200.0;
  ExplicitDynamics sim(p.lattice, {}, clamp(left), o);
  const double e0 = sim.energy().total();
  for (int k = 0; k < 20000; ++k) sim.step();
  const EnergyLedger e = sim.energy();
  EXPECT_LT(e.total(), 0.5 * e0);
  EXPECT_GT(e.damping_dissipation, 0.5 * e0);
  EXPECT_LT(std::abs(e.balance()) / e0, 1e-4);
  std::printf("damped: energy left %.2e of E0, |balance| %.2e of E0\n", e.total() / e0,
              std::abs(e.balance()) / e0);
}

// The bar below: clamped on the left, its right end pulled at 0.05 m/s (ramped on over
// 20 us), 50 N (and `moment`) on each top node, ramped on over 50 us.
struct PulledBar {
  std::vector<PrescribedMotion> motions;
  TimedLoad load;
};
PulledBar pulled_bar(const Problem& p, double moment) {
  PulledBar b;
  b.motions = clamp(p.mesh.node_groups.at("left"));
  b.motions.push_back({PrescribedMotion::Kind::velocity, p.mesh.node_groups.at("right"), 0, 0.05,
                       TimeFunction::ramp(0.0, 2e-5)});
  for (int a : p.mesh.node_groups.at("top")) {
    b.load.node.push_back(a);
    b.load.fx.push_back(0.0);
    b.load.fy.push_back(50.0);
    b.load.moment.push_back(moment);
  }
  b.load.fn = TimeFunction::ramp(0.0, 5e-5);
  return b;
}

// A bar pulled at one end at constant velocity, with a tip load ramped on: the work of the
// driven end (its reaction) and of the load goes into kinetic and elastic energy.
TEST(ExplicitDynamics, WorkOfPrescribedVelocityAndLoadsBalancesTheEnergy) {
  auto p = steel_plate(ElementModel::lsma, 0.5, 0.05, 20, 2);
  const PulledBar bar = pulled_bar(p, 0.0);
  ExplicitDynamics sim(p.lattice, {bar.load}, bar.motions, {});
  for (int k = 0; k < 20000; ++k) sim.step();
  const EnergyLedger e = sim.energy();
  EXPECT_GT(e.external_work, 0.0);
  EXPECT_LT(std::abs(e.balance()) / e.external_work, 1e-3);
  std::printf("driven end and load: |balance| %.2e of the external work\n",
              std::abs(e.balance()) / e.external_work);
  EXPECT_NEAR(p.lattice.nodes.u[p.mesh.node_groups.at("right")[0]], 0.05 * (sim.time() - 1e-5),
              1e-12);
}

// Damped (Beeman's full state) and undamped (the lean form) runs.
TEST(ExplicitDynamics, ResultsAreBitIdenticalForOneAndTwoThreads) {
  for (double damping : {10.0, 0.0}) {
    std::vector<std::vector<double>> results;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      auto p = steel_plate(ElementModel::lsma, 1.0, 0.5, 100, 50);
      DynamicsOptions o;
      o.mass_damping = damping;
      for (int a = 0; a < p.mesh.n_nodes(); ++a)
        p.lattice.nodes.v[a] = 1e-5 * std::sin(7 * p.mesh.x[a]) * p.mesh.y[a];
      ExplicitDynamics sim(p.lattice, {}, clamp(p.mesh.node_groups.at("left")), o);
      for (int k = 0; k < 200; ++k) sim.step();
      std::vector<double> r = p.lattice.nodes.u;
      r.insert(r.end(), p.lattice.nodes.phi.begin(), p.lattice.nodes.phi.end());
      r.insert(r.end(), sim.velocity(1).begin(), sim.velocity(1).end());
      const EnergyLedger e = sim.energy();
      r.push_back(e.total());
      r.push_back(e.damping_dissipation);
      results.push_back(r);
    }
    omp_set_num_threads(omp_get_num_procs());
    ASSERT_EQ(results[0].size(), results[1].size());
    EXPECT_EQ(std::memcmp(results[0].data(), results[1].data(), results[0].size() * sizeof(double)),
              0)
        << "damping " << damping;
  }
}

// The lean form (drift velocity w, velocities formed on demand) is Beeman's scheme rewritten
// exactly: with loads, a prescribed velocity, clamps and an initial velocity field, it
// follows the full-state run to round-off, positions, velocities and the energy ledger.
TEST(ExplicitDynamics, LeanFormFollowsBeemansFullStateToRoundOff) {
  for (auto model : {ElementModel::lsma, ElementModel::cst}) {
    struct Run {
      std::vector<double> u, v, phi, vel_v, vel_phi;
      EnergyLedger e;
    };
    std::vector<Run> runs;
    for (bool full : {true, false}) {
      auto p = steel_plate(model, 0.5, 0.05, 20, 2);
      const PulledBar bar = pulled_bar(p, has_rotation(model) ? 1e-2 : 0.0);
      DynamicsOptions o;
      o.full_beeman_state = full;
      ExplicitDynamics sim(p.lattice, {bar.load}, bar.motions, o);
      for (int a = 0; a < p.mesh.n_nodes(); ++a)
        sim.set_velocity(a, 1, 0.01 * std::sin(9 * p.mesh.x[a]));
      Run r;
      for (int k = 0; k < 3000; ++k) {
        sim.step();
        if (k == 1500) r.e = sim.energy();  // forming velocities mid-run must not disturb it
      }
      r.e = sim.energy();
      r.u = p.lattice.nodes.u, r.v = p.lattice.nodes.v, r.phi = p.lattice.nodes.phi;
      r.vel_v = sim.velocity(1), r.vel_phi = sim.velocity(2);
      runs.push_back(r);
    }
    auto rel_diff = [](const std::vector<double>& a, const std::vector<double>& b) {
      double d = 0, s = 0;
      for (std::size_t k = 0; k < a.size(); ++k)
        d = std::max(d, std::abs(a[k] - b[k])), s = std::max(s, std::abs(a[k]));
      return s > 0 ? d / s : d;
    };
    const Run &full = runs[0], &lean = runs[1];
    EXPECT_LT(rel_diff(full.u, lean.u), 1e-11) << to_string(model);
    EXPECT_LT(rel_diff(full.v, lean.v), 1e-11) << to_string(model);
    EXPECT_LT(rel_diff(full.vel_v, lean.vel_v), 1e-10) << to_string(model);
    if (has_rotation(model)) {
      EXPECT_LT(rel_diff(full.phi, lean.phi), 1e-11) << to_string(model);
      EXPECT_LT(rel_diff(full.vel_phi, lean.vel_phi), 1e-10) << to_string(model);
    }
    EXPECT_GT(full.e.external_work, 0.0);
    EXPECT_NEAR(lean.e.kinetic_translational, full.e.kinetic_translational,
                1e-10 * full.e.external_work);
    EXPECT_NEAR(lean.e.elastic, full.e.elastic, 1e-10 * full.e.external_work);
    EXPECT_NEAR(lean.e.external_work, full.e.external_work, 1e-10 * full.e.external_work);
    EXPECT_NEAR(lean.e.balance(), full.e.balance(), 1e-10 * full.e.external_work);
    std::printf(
        "%s: lean vs full state after 3000 steps: u %.1e, v %.1e, velocity %.1e, balance %.1e of "
        "the work\n",
        to_string(model).c_str(), rel_diff(full.u, lean.u), rel_diff(full.v, lean.v),
        rel_diff(full.vel_v, lean.vel_v),
        std::abs(lean.e.balance() - full.e.balance()) / full.e.external_work);
  }
}

TEST(DynamicRelaxation, ReachesTheStaticSolution) {
  for (auto model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt}) {
    auto p = steel_plate(model, 0.2, 0.1, 10, 5);
    BoundaryConditions bc(p.mesh.n_nodes());
    for (int d = 0; d < 3; ++d) add_support(bc, p.mesh.node_groups.at("left"), d, 0.0);
    add_total_load(bc, p.mesh.node_groups.at("right"), 2e4, -1e4, 0.0);
    const StaticSolution s = solve_static(p.lattice, bc);
    const RelaxationResult r = relax_to_equilibrium(p.lattice, bc, 1e-11);
    ASSERT_TRUE(r.converged) << to_string(model) << " residual " << r.relative_residual;
    double err = 0, scale = 0;
    for (int a = 0; a < p.mesh.n_nodes(); ++a) {
      err = std::max(
          {err, std::abs(p.lattice.nodes.u[a] - s.u[a]), std::abs(p.lattice.nodes.v[a] - s.v[a])});
      scale = std::max({scale, std::abs(s.u[a]), std::abs(s.v[a])});
    }
    EXPECT_LT(err / scale, 1e-6) << to_string(model) << " after " << r.iterations << " iterations";
    std::printf("%s: relaxed within %.2e of the static solve, %ld iterations\n",
                to_string(model).c_str(), err / scale, static_cast<long>(r.iterations));
  }
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

// Issue 4 (iii): a free body set spinning (one full turn over 1e4 steps) with the objective
// node-frame forces keeps its energy and angular momentum. Both are measured here, not by
// the ledger: energy = kinetic + the linear elastic energy of the displacement with the
// body's best-fit rotation removed (objective); angular momentum about the centroid,
// sum m (x v_y - y v_x) + J phi_dot.
TEST(ExplicitDynamics, FreeSpinningBodyKeepsEnergyAndAngularMomentumWithObjectiveForces) {
  auto p = steel_plate(ElementModel::lsma, 0.1, 0.1, 8, 8);
  const int n = p.mesh.n_nodes();
  const auto& nd = p.lattice.nodes;
  double mass = 0, cx = 0, cy = 0;
  for (int a = 0; a < n; ++a) {
    mass += nd.mass[a];
    cx += nd.mass[a] * nd.x0[a];
    cy += nd.mass[a] * nd.y0[a];
  }
  cx /= mass;
  cy /= mass;
  const Eigen::SparseMatrix<double> K = assemble_lattice_stiffness(p.lattice);
  struct Drift {
    double energy, momentum, turned;
  };
  FeModel fe;
  fe.model = ElementModel::lsma;
  fe.plane = PlaneState::stress;
  fe.thickness = 0.01;
  fe.region_material = {Material{"steel", 210e9, 0.3, 7800}};
  add_element_blocks(p.mesh, fe, p.lattice);
  auto spin = [&](SpringForceModel model) {
    Lattice saved = p.lattice;
    DynamicsOptions o;
    o.forces = model;
    ExplicitDynamics probe(p.lattice, {}, {}, o);
    const double omega = 2 * M_PI / (1e4 * probe.dt());
    ExplicitDynamics sim(p.lattice, {}, {}, o);
    for (int a = 0; a < n; ++a) {
      sim.set_velocity(a, 0, -omega * (nd.y0[a] - cy));
      sim.set_velocity(a, 1, omega * (nd.x0[a] - cx));
      sim.set_velocity(a, 2, omega);
    }
    auto measure = [&](double& energy, double& momentum) {
      const auto &vu = sim.velocity(0), &vv = sim.velocity(1), &vp = sim.velocity(2);
      double T = 0, Lz = 0, xc = 0, yc = 0;
      for (int a = 0; a < n; ++a) {
        xc += nd.mass[a] * (nd.x0[a] + nd.u[a]) / mass;
        yc += nd.mass[a] * (nd.y0[a] + nd.v[a]) / mass;
      }
      double s11 = 0, s12 = 0, s21 = 0, s22 = 0;  // sum m (x - xc)(X - Xc)^T: best-fit rotation
      for (int a = 0; a < n; ++a) {
        const double x = nd.x0[a] + nd.u[a] - xc, y = nd.y0[a] + nd.v[a] - yc;
        const double X = nd.x0[a] - cx, Y = nd.y0[a] - cy;
        T += 0.5 * nd.mass[a] * (vu[a] * vu[a] + vv[a] * vv[a]) +
             0.5 * nd.inertia[a] * vp[a] * vp[a];
        Lz += nd.mass[a] * (x * vv[a] - y * vu[a]) + nd.inertia[a] * vp[a];
        s11 += nd.mass[a] * x * X;
        s12 += nd.mass[a] * x * Y;
        s21 += nd.mass[a] * y * X;
        s22 += nd.mass[a] * y * Y;
      }
      const double th = std::atan2(s21 - s12, s11 + s22);
      Eigen::VectorXd d(3 * n);
      for (int a = 0; a < n; ++a) {
        const double x = nd.x0[a] + nd.u[a] - xc, y = nd.y0[a] + nd.v[a] - yc;
        d[3 * a] = std::cos(th) * x + std::sin(th) * y - (nd.x0[a] - cx);
        d[3 * a + 1] = -std::sin(th) * x + std::cos(th) * y - (nd.y0[a] - cy);
        d[3 * a + 2] = nd.phi[a] - th;
      }
      energy = T + 0.5 * d.dot(K * d);
      momentum = Lz;
    };
    double e0, l0, e, l;
    measure(e0, l0);
    double worst_e = 0, worst_l = 0;
    for (int k = 1; k <= 10000; ++k) {
      sim.step();
      if (k % 100 == 0) {
        measure(e, l);
        worst_e = std::max(worst_e, std::abs(e - e0) / e0);
        worst_l = std::max(worst_l, std::abs(l - l0) / std::abs(l0));
      }
    }
    double turned = 0;  // the body did turn once: phi follows
    for (int a = 0; a < n; ++a) turned += nd.phi[a] / n;
    p.lattice = saved;
    return Drift{worst_e, worst_l, turned};
  };
  const Drift frame = spin(SpringForceModel::node_frame);
  EXPECT_NEAR(frame.turned, 2 * M_PI, 0.05);
  EXPECT_LT(frame.energy, 1e-6);
  EXPECT_LT(frame.momentum, 1e-6);
  const Drift element = spin(SpringForceModel::element_corotated);
  EXPECT_NEAR(element.turned, 2 * M_PI, 0.05);
  EXPECT_LT(element.energy, 1e-6);
  EXPECT_LT(element.momentum, 1e-6);
  // The linear springs on global differences are not objective: the same spin strains them.
  const Drift linear = spin(SpringForceModel::linear);
  EXPECT_GT(linear.energy, 1e-2);
}

}  // namespace
}  // namespace lsma
