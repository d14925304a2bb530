#include "lsma/dynamics/explicit_dynamics.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

#include "lsma/core/error.hpp"
#include "lsma/dynamics/ledger_sums.hpp"
#include "lsma/fracture/fracture.hpp"

namespace lsma {

namespace {
// Node blocks of the velocity pass (its parallel loop's unit).
constexpr int node_block = 1024;
int node_blocks(int n) { return (n + node_block - 1) / node_block; }
}  // namespace

ExplicitDynamics::ExplicitDynamics(Lattice& lat, std::vector<TimedLoad> loads,
                                   std::vector<PrescribedMotion> motions, DynamicsOptions options)
    : lat_(lat),
      loads_(std::move(loads)),
      motions_(std::move(motions)),
      alpha_(options.mass_damping),
      force_model_(options.forces),
      frame_kernel_(options.frame),
      elements_(&lat.elements),
      fracture_(options.fracture),
      walls_(options.walls),
      after_positions_(options.after_positions),
      finish_positions_(options.finish_positions),
      overlap_nodes_(options.overlap_nodes),
      work_terms_(options.work_terms),
      any_spring_broke_(options.any_spring_broke) {
  LSMA_REQUIRE(!(fracture_ && force_model_ == SpringForceModel::element_corotated),
               "dynamics: fracture works with the linear or node-frame spring forces, not element "
               "co-rotation");
  LSMA_REQUIRE(
      !finish_positions_ || (overlap_nodes_ && force_model_ != SpringForceModel::element_corotated),
      "dynamics: the overlapped exchange needs its nodes and the linear or node-frame "
      "forces");
  LSMA_REQUIRE(force_model_ != SpringForceModel::element_corotated || !elements_->empty(),
               "dynamics: element co-rotated forces need the triangles' blocks "
               "(lat.elements: add_element_blocks)");
  // -1/2 f . d is the energy of the linear springs only: for the objective forces the ledger
  // takes the co-rotated triangles' energy (docs/fracture.md §3), where their blocks are there
  // and, with fracture, the broken springs release their triangles.
  // (cst has no phi: its node-frame option runs the linear springs, see
  // forces_at_current_position.)
  const bool objective = force_model_ == SpringForceModel::element_corotated ||
                         (force_model_ == SpringForceModel::node_frame && lat.has_rotation());
  triangle_energy_ =
      objective && !elements_->empty() && (!fracture_ || fracture_->releases_triangles());
  const int n = lat.n_nodes();
  nd_ = lat.dofs_per_node;
  if (walls_ && !walls_->empty()) {
    std::vector<double> rows(3 * static_cast<std::size_t>(n), 0.0);
    const double wall_lambda = walls_->add_stiffness_bounds(lat, rows);
    bound_ = stable_time_step(lat, rows, wall_lambda);
  } else {
    walls_ = nullptr;
    bound_ = stable_time_step(lat);
  }
  dt_ = time_step(bound_, options);
  x_ = {lat.nodes.u.data(), lat.nodes.v.data(), lat.nodes.phi.data()};
  m_ = {lat.nodes.mass.data(), lat.nodes.mass.data(), lat.nodes.inertia.data()};
  lean_ = alpha_ == 0 && !fracture_ && !options.full_beeman_state;
  for (auto* arrays : {&vel_, &fint_, &fint_other_, &fext_, &fext_new_})
    for (auto& a : *arrays) a.assign(n, 0.0);
  if (lean_)
    for (auto& a : drift_) a.assign(n, 0.0);
  else
    for (auto* arrays : {&acc_, &acc_prev_})
      for (auto& a : *arrays) a.assign(n, 0.0);
  inv_mass_.assign(n, 0.0);
  inv_inertia_.assign(n, 0.0);
  for (int a = 0; a < n; ++a) {
    inv_mass_[a] = 1.0 / lat.nodes.mass[a];
    if (nd_ == 3) inv_inertia_[a] = 1.0 / lat.nodes.inertia[a];
  }
  inv_m_ = {inv_mass_.data(), inv_mass_.data(), inv_inertia_.data()};
  if (alpha_ > 0) damping_.assign(n, 0.0);
  is_driven_.assign(3 * static_cast<std::size_t>(n), 0);
  // Each driven DOF in driven_dofs() order, with the last motion that names it (a later motion
  // of the same DOF replaces the earlier one); phi is no DOF of cst.
  std::vector<int> driven_index(3 * static_cast<std::size_t>(n), -1);
  for (const auto& [a, dof] : driven_dofs(n, nd_, motions_)) {
    const std::size_t g = 3 * static_cast<std::size_t>(a) + dof;
    is_driven_[g] = 1;
    driven_index[g] = static_cast<int>(driven_.size());
    driven_.push_back({a, dof, -1, x_[dof][a]});
  }
  for (int k = 0; k < static_cast<int>(motions_.size()); ++k)
    for (int a : motions_[k].nodes)
      if (motions_[k].dof < nd_)
        driven_[driven_index[3 * static_cast<std::size_t>(a) + motions_[k].dof]].motion = k;
  reaction_.assign(driven_.size(), 0.0);
  old_driven_.assign(driven_.size(), 0.0);
  loaded_ = loaded_dofs(n, nd_, loads_);
  old_loaded_.assign(loaded_.size(), 0.0);
  load_now_.assign(loaded_.size(), 0.0);
  load_new_.assign(loaded_.size(), 0.0);
  if (walls_) {
    std::vector<char> pushed(2 * static_cast<std::size_t>(n), 0);
    for (int w = 0; w < walls_->size(); ++w)
      for (std::size_t i = 0; i < walls_->wall(w).nodes.size(); ++i) {
        const int a = walls_->local_node(w, i);  // -1: another rank's point
        for (int k = 0; a >= 0 && k < 2; ++k)
          if (!pushed[2 * static_cast<std::size_t>(a) + k]++) wall_dofs_.emplace_back(a, k);
      }
  }
  start();
}

double ExplicitDynamics::time_step(const TimeStepBound& bound, const DynamicsOptions& options) {
  LSMA_REQUIRE(!(options.dt < 0), "dynamics: dt must be > 0 (0: the default)");
  LSMA_REQUIRE(!(options.dt > 0 && options.dt_safety > 0) && options.dt_safety <= 1.0,
               "dynamics: give dt or dt_safety (in (0, 1]), not both");
  if (options.dt > bound.dt_limit) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "dynamics: dt = %.6g s exceeds the stable limit %.6g s (Gershgorin bound on "
                  "lambda_max(M^-1 K), set by %s %d, DOF %s)",
                  options.dt, bound.dt_limit,
                  bound.critical_node < 0 ? "a free rigid wall, point" : "lattice point",
                  bound.critical_node,
                  bound.critical_dof < 0    ? "x, y"
                  : bound.critical_dof == 2 ? "phi"
                  : bound.critical_dof == 1 ? "v"
                                            : "u");
    throw InputError(buf);
  }
  return options.dt > 0
             ? options.dt
             : (options.dt_safety > 0 ? options.dt_safety : default_dt_safety) * bound.dt_limit;
}

std::vector<std::pair<int, int>> ExplicitDynamics::driven_dofs(
    int n, int nd, const std::vector<PrescribedMotion>& motions) {
  std::vector<std::pair<int, int>> out;
  std::vector<char> seen(3 * static_cast<std::size_t>(n), 0);
  for (const auto& m : motions)
    for (int a : m.nodes)
      if (m.dof < nd && !seen[3 * static_cast<std::size_t>(a) + m.dof]++)
        out.emplace_back(a, m.dof);
  return out;
}

std::vector<std::pair<int, int>> ExplicitDynamics::loaded_dofs(
    int n, int nd, const std::vector<TimedLoad>& loads) {
  std::vector<std::pair<int, int>> out;
  std::vector<char> loaded(3 * static_cast<std::size_t>(n), 0);
  for (const auto& l : loads)
    for (int a : l.node)
      for (int k = 0; k < nd; ++k)
        if (!loaded[3 * static_cast<std::size_t>(a) + k]++) out.emplace_back(a, k);
  return out;
}

void ExplicitDynamics::set_velocity(int node, int dof, double value) {
  if (steps_ > 0 || is_driven_[3 * static_cast<std::size_t>(node) + dof]) return;
  vel_[dof][node] = value;
  start();  // accelerations (damping) and the initial energy depend on it
}

double ExplicitDynamics::prescribed_value(const Driven& d, double t) const {
  const PrescribedMotion& p = motions_[d.motion];
  if (p.kind == PrescribedMotion::Kind::velocity) return d.start + p.amplitude * p.fn.integral(t);
  return d.start + p.amplitude * (p.fn(t) - p.fn(0.0));
}

// The applied forces at time t and the current positions: the loads, then the rigid walls'
// contact forces (walls_ moved to t before). Only the (node, DOF) pairs in loaded_ and
// wall_dofs_ are ever non-zero in f: clearing them is enough. load_values: the loads alone at
// loaded_, whose work the trapezoid of step() integrates (the walls' is their own).
void ExplicitDynamics::external_forces(double t, std::array<std::vector<double>, 3>& f,
                                       std::vector<double>& load_values) {
  for (const auto& [a, k] : loaded_) f[k][a] = 0.0;
  for (const auto& [a, k] : wall_dofs_) f[k][a] = 0.0;
  for (const auto& l : loads_) {
    const double s = l.fn(t);
    for (std::size_t k = 0; k < l.node.size(); ++k) {
      f[0][l.node[k]] += s * l.fx[k];
      f[1][l.node[k]] += s * l.fy[k];
      if (nd_ == 3) f[2][l.node[k]] += s * l.moment[k];
    }
  }
  for (std::size_t r = 0; r < loaded_.size(); ++r)
    load_values[r] = f[loaded_[r].second][loaded_[r].first];
  if (walls_) walls_->add_forces(lat_, x_[0], x_[1], f[0].data(), f[1].data());
}

void ExplicitDynamics::forces_at_current_position() {
  spring_forces_at_current_position();
  if (fracture_)
    fracture_->add_contact_forces(lat_, x_[0], x_[1], fint_[0].data(), fint_[1].data());
}

void ExplicitDynamics::spring_forces_at_current_position() {
  if (force_model_ == SpringForceModel::element_corotated)
    element_corotated_forces(*elements_, lat_.nodes, x_[0], x_[1], x_[2], fint_[0].data(),
                             fint_[1].data(), fint_[2].data());
  else if (force_model_ == SpringForceModel::node_frame && lat_.has_rotation())
    frame_kernel_.compute(lat_, x_[0], x_[1], x_[2], fint_[0].data(), fint_[1].data(),
                          fint_[2].data());
  else
    kernel_.compute(lat_, x_[0], x_[1], x_[2], fint_[0].data(), fint_[1].data(), fint_[2].data());
}

// The force the support exerts so that the DOF follows its history: m a = f_int + f_ext + R.
double ExplicitDynamics::reaction(const Driven& d, double acceleration) const {
  return m_[d.dof][d.node] * acceleration - fint_[d.dof][d.node] - fext_[d.dof][d.node];
}

void ExplicitDynamics::start() {
  const int n = lat_.n_nodes();
  for (const auto& d : driven_) x_[d.dof][d.node] = prescribed_value(d, 0.0);
  for (const auto& d : driven_) {
    const PrescribedMotion& p = motions_[d.motion];
    vel_[d.dof][d.node] = p.kind == PrescribedMotion::Kind::velocity
                              ? p.amplitude * p.fn(0.0)
                              : (prescribed_value(d, dt_) - prescribed_value(d, 0.0)) / dt_;
  }
  forces_at_current_position();
  if (walls_) walls_->start(dt_);
  external_forces(0.0, fext_, load_now_);
  if (walls_) walls_->commit();
  if (lean_) {  // w(0) = v(0) + a(0) dt / 2, as Beeman's start a(-dt) = a(0) gives
    for (int k = 0; k < nd_; ++k)
      for (int a = 0; a < n; ++a)
        drift_[k][a] = vel_[k][a] + (fint_[k][a] + fext_[k][a]) * inv_m_[k][a] * (0.5 * dt_);
    fint_other_ = fint_;  // the forces "before" t = 0, for v(t) = ... + a(t - dt) dt / 6
    fext_new_ = fext_;
    velocities_current_ = true;
  }
  for (int k = 0; k < nd_ && !lean_; ++k)
    for (int a = 0; a < n; ++a) {
      if (is_driven_[3 * static_cast<std::size_t>(a) + k]) continue;
      acc_[k][a] = (fint_[k][a] + fext_[k][a] - alpha_ * m_[k][a] * vel_[k][a]) / m_[k][a];
      acc_prev_[k][a] = acc_[k][a];  // Beeman start: a(-dt) = a(0)
    }
  // The reactions at t = 0 with the acceleration the history prescribes over the first step
  // (as step() forms it at the end of each step): a velocity history that ramps up from rest
  // needs a force from the start, and the first step's trapezoid of the work would otherwise
  // miss half of what the driven points' kinetic energy takes (K = 2 W after step 1).
  for (std::size_t r = 0; r < driven_.size(); ++r) {
    const Driven& d = driven_[r];
    const PrescribedMotion& p = motions_[d.motion];
    const double a0 = p.kind == PrescribedMotion::Kind::velocity
                          ? p.amplitude * (p.fn(dt_) - p.fn(0.0)) / dt_
                          : 0.0;
    reaction_[r] = reaction(d, a0);
  }
  initial_total_ = energy().total();
}

// Positions, all DOFs of a node in one pass (docs/model.md §7):
//   x += v dt + (4 a - a_prev) dt^2 / 6.
// Driven DOFs are moved too and then overwritten by step() with their histories: no branch.
template <int ND>
void ExplicitDynamics::move() {
  const int n = lat_.n_nodes();
  const double dt = dt_, c_x = dt * dt / 6.0;
  double* __restrict xu = x_[0];
  double* __restrict xv = x_[1];
  double* __restrict xp = x_[2];
  const double* __restrict vu = vel_[0].data();
  const double* __restrict vv = vel_[1].data();
  const double* __restrict vp = vel_[2].data();
  const double* __restrict au = acc_[0].data();
  const double* __restrict av = acc_[1].data();
  const double* __restrict ap = acc_[2].data();
  const double* __restrict pu = acc_prev_[0].data();
  const double* __restrict pv = acc_prev_[1].data();
  const double* __restrict pp = acc_prev_[2].data();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    xu[i] += vu[i] * dt + (4.0 * au[i] - pu[i]) * c_x;
    xv[i] += vv[i] * dt + (4.0 * av[i] - pv[i]) * c_x;
    if constexpr (ND == 3) xp[i] += vp[i] * dt + (4.0 * ap[i] - pp[i]) * c_x;
  }
}

// Beeman's velocity update of every free DOF, block by block of nodes:
//   v_p = v + (3 a - a_prev) dt / 2,   a_new = (f_int + f_ext - alpha m v_p) / m,
//   v  += (2 a_new + 5 a - a_prev) dt / 6,   a_prev = a,   a = a_new,
// and, with damping, each node's dissipation: the trapezoid of each DOF's power alpha m v^2
// over the step, d += alpha m (v^2 + v_new^2) dt / 2, added for u, v, phi in turn. What a node
// dissipated depends on that node alone, so the ledger's exact sum of them
// (dynamics/ledger_sums.hpp) is the same for any thread count or split between ranks. (The
// block's slice of d stays in cache over the DOFs: one read and write of d per node and step.)
template <int ND, bool Loads, bool Damping>
void ExplicitDynamics::accelerate() {
  const int n = lat_.n_nodes();
  const int blocks = node_blocks(n);
  const char* __restrict driven = is_driven_.data();
  const double alpha = alpha_, c_pred = 0.5 * dt_, c_v = dt_ / 6.0, c_d = 0.5 * alpha_ * dt_;
#pragma omp parallel for schedule(static)
  for (int b = 0; b < blocks; ++b) {
    const int begin = b * node_block, end = std::min(n, begin + node_block);
    for (int k = 0; k < ND; ++k) {
      double* __restrict v = vel_[k].data();
      double* __restrict a = acc_[k].data();
      double* __restrict ap = acc_prev_[k].data();
      const double* __restrict f = fint_[k].data();
      const double* __restrict fx = fext_new_[k].data();
      const double* __restrict m = m_[k];
      const double* __restrict minv = inv_m_[k];
      double* __restrict dissipated = Damping ? damping_.data() : nullptr;
      for (int i = begin; i < end; ++i) {
        if (driven[3 * static_cast<std::size_t>(i) + k]) continue;
        double force = f[i];
        if constexpr (Loads) force += fx[i];
        if constexpr (Damping) force -= alpha * m[i] * (v[i] + (3.0 * a[i] - ap[i]) * c_pred);
        const double a_new = force * minv[i];
        const double v_old = v[i];
        const double v_new = v_old + (2.0 * a_new + 5.0 * a[i] - ap[i]) * c_v;
        v[i] = v_new;
        ap[i] = a[i];
        a[i] = a_new;
        if constexpr (Damping) dissipated[i] += c_d * m[i] * (v_old * v_old + v_new * v_new);
      }
    }
  }
}

// Lean form, positions: x += w dt. Driven DOFs are moved too and then overwritten by step().
template <int ND>
void ExplicitDynamics::drift() {
  const int n = lat_.n_nodes();
  const double dt = dt_;
  double* __restrict xu = x_[0];
  double* __restrict xv = x_[1];
  double* __restrict xp = x_[2];
  const double* __restrict wu = drift_[0].data();
  const double* __restrict wv = drift_[1].data();
  const double* __restrict wp = drift_[2].data();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    xu[i] += wu[i] * dt;
    xv[i] += wv[i] * dt;
    if constexpr (ND == 3) xp[i] += wp[i] * dt;
  }
}

// Lean form, drift velocities: w += a(t+dt) dt with a = (f_int + f_ext) / m, at every DOF (a
// driven DOF's w is never read: its position and velocity follow its history).
template <int ND, bool Loads>
void ExplicitDynamics::kick() {
  const int n = lat_.n_nodes();
  const double dt = dt_;
  double* __restrict w[3] = {drift_[0].data(), drift_[1].data(), drift_[2].data()};
  const double* __restrict f[3] = {fint_[0].data(), fint_[1].data(), fint_[2].data()};
  const double* __restrict fx[3] = {fext_new_[0].data(), fext_new_[1].data(), fext_new_[2].data()};
  const double* __restrict minv = inv_mass_.data();
  const double* __restrict jinv = inv_inertia_.data();
#pragma omp parallel for schedule(static)
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < ND; ++k) {
      double force = f[k][i];
      if constexpr (Loads) force += fx[k][i];
      w[k][i] += force * (k < 2 ? minv[i] : jinv[i]) * dt;
    }
  }
}

// Lean form: v(t) = w(t) - 2/3 a(t) dt + 1/6 a(t - dt) dt at the free DOFs, a(t) from this
// step's forces (fint_, fext_), a(t - dt) from the previous step's (fint_other_, fext_new_),
// each formed exactly as kick() formed it. Driven DOFs keep the velocity step() gave them.
void ExplicitDynamics::form_velocities() const {
  if (!lean_ || velocities_current_) return;
  const int n = lat_.n_nodes();
  const double c_now = 2.0 / 3.0 * dt_, c_before = dt_ / 6.0;
  for (int k = 0; k < nd_; ++k) {
    const double* minv = inv_m_[k];
#pragma omp parallel for schedule(static)
    for (int a = 0; a < n; ++a) {
      if (is_driven_[3 * static_cast<std::size_t>(a) + k]) continue;
      const double now = (fint_[k][a] + fext_[k][a]) * minv[a];
      const double before = (fint_other_[k][a] + fext_new_[k][a]) * minv[a];
      vel_[k][a] = drift_[k][a] - c_now * now + c_before * before;
    }
  }
  velocities_current_ = true;
}

void ExplicitDynamics::reactions(std::array<std::vector<double>, 3>& out) const {
  for (auto& a : out) a.assign(lat_.n_nodes(), 0.0);
  for (std::size_t r = 0; r < driven_.size(); ++r)
    out[driven_[r].dof][driven_[r].node] = reaction_[r];
}

double* ExplicitDynamics::exchanged_velocity(int dof) {
  LSMA_REQUIRE(!lean_, "exchanged_velocity: the lean form forms its velocities on demand");
  return vel_[dof].data();
}

const std::vector<double>& ExplicitDynamics::velocity(int dof) const {
  form_velocities();
  return vel_[dof];
}

// After a break: the forces after it take over. Where a spring broke and they jumped,
// Beeman's history restarts as at t = 0 (a_prev = a): extrapolating a(t) and a(t - dt) across the
// jump would put an O(dt) error into the energy with every break. Supports' reactions follow.
void ExplicitDynamics::restart_after_break(bool jump) {
  const int n = lat_.n_nodes();
  for (std::size_t r = 0; r < driven_.size(); ++r) {
    const Driven& d = driven_[r];
    reaction_[r] += fint_[d.dof][d.node] - fint_other_[d.dof][d.node];
  }
  // Softening alone changes the forces continuously (the damage grows by small steps): the
  // history stays valid, and restarting it at every step of a softening zone would make the
  // velocity update first order (an energy error that grows with every step). `jump`: a
  // spring broke by its strain somewhere.
  for (int k = 0; k < nd_ && jump; ++k) {
    const double* f_old = fint_[k].data();
    const double* f_new = fint_other_[k].data();
    for (int a = 0; a < n; ++a) {
      if (f_old[a] == f_new[a] || is_driven_[3 * static_cast<std::size_t>(a) + k]) continue;
      const double force = f_new[a] + fext_[k][a] - alpha_ * m_[k][a] * vel_[k][a];
      acc_[k][a] = acc_prev_[k][a] = force * inv_m_[k][a];
    }
  }
  std::swap(fint_, fint_other_);
}

void ExplicitDynamics::step() {
  const double dt = dt_, t_new = time_ + dt;

  // Work of loads and supports over the step needs the old positions of their DOFs.
  for (std::size_t r = 0; r < loaded_.size(); ++r)
    old_loaded_[r] = x_[loaded_[r].second][loaded_[r].first];
  for (std::size_t r = 0; r < driven_.size(); ++r)
    old_driven_[r] = x_[driven_[r].dof][driven_[r].node];
  double work = 0;

  // 1. positions; driven DOFs follow their histories
  if (lean_) {
    if (nd_ == 3)
      drift<3>();
    else
      drift<2>();
    std::swap(fint_, fint_other_);  // fint_other_: the forces at t, for v(t + dt)
  } else {
    if (nd_ == 3)
      move<3>();
    else
      move<2>();
  }
  for (const auto& d : driven_) x_[d.dof][d.node] = prescribed_value(d, t_new);
  if (walls_) walls_->move(t_new);
  if (after_positions_) after_positions_();

  // 2. forces at t + dt; with an overlapped exchange, the nodes that read a ghost again once
  // it has arrived. Springs strained past their threshold break at t + dt, after the
  // step's motion: the velocity update and the supports' work over the step use the forces
  // before the break, the next step those after it (fint_other_); the elastic energy that
  // the break releases goes to the fracture term of the ledger.
  if (finish_positions_) {
    spring_forces_at_current_position();
    finish_positions_();
    const std::vector<int>& at = *overlap_nodes_;
    if (force_model_ == SpringForceModel::node_frame && lat_.has_rotation())
      frame_kernel_.compute_at(lat_, at, x_[0], x_[1], x_[2], fint_[0].data(), fint_[1].data(),
                               fint_[2].data());
    else
      kernel_.compute_at(lat_, at, x_[0], x_[1], x_[2], fint_[0].data(), fint_[1].data(),
                         fint_[2].data());
    if (fracture_)
      fracture_->add_contact_forces(lat_, x_[0], x_[1], fint_[0].data(), fint_[1].data());
  } else {
    forces_at_current_position();
  }
  const bool broke =
      fracture_ && fracture_->break_pass(lat_, x_[0], x_[1], x_[2], t_new, steps_ + 1,
                                         vel_[0].data(), vel_[1].data()) > 0;
  bool spring_broke = fracture_ && fracture_->last_broken() > 0;
  if (fracture_ && any_spring_broke_) spring_broke = any_spring_broke_(spring_broke);
  // A step whose only change is damage growing below 1 (no spring broken, no triangle
  // released, no contact acting) changes the node-frame forces only at the nodes of the
  // damaged triangles: each node's force reads only its own springs' blocks and frame weights
  // (forces/node_frame_forces.hpp), and only those of the damaged triangles' springs changed.
  // The forces after the change are then those nodes' alone, evaluated after the step's
  // update, with the bits a whole pass gives them (no second pass over the lattice).
  std::vector<int> damaged_nodes;
  const bool local_change =
      broke && fracture_->releases_triangles() && force_model_ == SpringForceModel::node_frame &&
      lat_.has_rotation() && !spring_broke && fracture_->last_released().empty() &&
      fracture_->contact().active() == 0 &&
      std::all_of(fracture_->last_damaged().begin(), fracture_->last_damaged().end(),
                  [](const DamageStep& d) { return d.after < 1.0; });
  if (local_change) {
    for (const DamageStep& d : fracture_->last_damaged()) {
      for (int a : elements_->tri[d.triangle]) damaged_nodes.push_back(a);
      softening_dissipation_ +=
          (d.after - d.before) *
          ledger_triangle_energy(lat_, triangle_energy_, d.triangle, x_[0], x_[1], x_[2]);
    }
    std::sort(damaged_nodes.begin(), damaged_nodes.end());
    damaged_nodes.erase(std::unique(damaged_nodes.begin(), damaged_nodes.end()),
                        damaged_nodes.end());
  } else if (broke) {
    // With the triangles released, what a step's changes dissipate is read off the triangles
    // themselves: a released one gives up the stiffness it had left, a softening one the part
    // its damage took, each times its undamaged energy (>= 0). Without the release (the
    // paper's literal reading, kept for comparison) only the drop of the elastic term is left.
    const bool per_triangle = fracture_->releases_triangles();
    const double before = per_triangle ? 0.0 : elastic_energy();
    std::swap(fint_, fint_other_);
    forces_at_current_position();
    if (per_triangle) {
      auto energy_of = [&](int e) {
        return ledger_triangle_energy(lat_, triangle_energy_, e, x_[0], x_[1], x_[2]);
      };
      for (const auto& [e, weight] : fracture_->last_released())
        fracture_dissipation_ += weight * energy_of(e);
      for (const DamageStep& d : fracture_->last_damaged())
        softening_dissipation_ += (d.after - d.before) * energy_of(d.triangle);
    } else {
      fracture_dissipation_ += before - elastic_energy();
    }
    std::swap(fint_, fint_other_);  // fint_: before the break, as the step needs
  }
  const bool loads = !loads_.empty() || walls_, damping = alpha_ > 0;
  if (loads) external_forces(t_new, fext_new_, load_new_);

  // 3. accelerations and velocities (damping through the velocity predictor), and the
  // damping power at t + dt
  if (lean_) {
    if (nd_ == 3) {
      if (loads)
        kick<3, true>();
      else
        kick<3, false>();
    } else {
      if (loads)
        kick<2, true>();
      else
        kick<2, false>();
    }
    velocities_current_ = false;
  } else if (nd_ == 3) {
    if (loads) {
      if (damping)
        accelerate<3, true, true>();
      else
        accelerate<3, true, false>();
    } else {
      if (damping)
        accelerate<3, false, true>();
      else
        accelerate<3, false, false>();
    }
  } else {
    if (loads) {
      if (damping)
        accelerate<2, true, true>();
      else
        accelerate<2, true, false>();
    } else {
      if (damping)
        accelerate<2, false, true>();
      else
        accelerate<2, false, false>();
    }
  }
  std::swap(fext_, fext_new_);
  if (walls_) walls_->commit();

  // 4. driven DOFs: velocity from the history, reaction from m a = f_int + f_ext + R
  for (std::size_t r = 0; r < driven_.size(); ++r) {
    const Driven& d = driven_[r];
    const PrescribedMotion& p = motions_[d.motion];
    const double v_old = vel_[d.dof][d.node];
    const double v_new = p.kind == PrescribedMotion::Kind::velocity
                             ? p.amplitude * p.fn(t_new)
                             : (x_[d.dof][d.node] - old_driven_[r]) / dt;
    vel_[d.dof][d.node] = v_new;
    const double r_new = reaction(d, (v_new - v_old) / dt);
    const double term = 0.5 * (reaction_[r] + r_new) * (x_[d.dof][d.node] - old_driven_[r]);
    work += term;
    if (work_terms_) work_terms_->push_back(term);
    reaction_[r] = r_new;
  }
  if (local_change) {
    // As restart_after_break() without a jump: the supports' reactions follow the forces
    // after the change, Beeman's history stays, and fint_ holds the forces after the change.
    std::vector<double> before(driven_.size());
    for (std::size_t r = 0; r < driven_.size(); ++r)
      before[r] = fint_[driven_[r].dof][driven_[r].node];
    frame_kernel_.compute_at(lat_, damaged_nodes, x_[0], x_[1], x_[2], fint_[0].data(),
                             fint_[1].data(), fint_[2].data());
    for (std::size_t r = 0; r < driven_.size(); ++r)
      reaction_[r] += before[r] - fint_[driven_[r].dof][driven_[r].node];
  } else if (broke) {
    restart_after_break(spring_broke);
  }
  // Loads: trapezoid (f_old + f_new)/2 . (x_new - x_old).
  for (std::size_t r = 0; r < loaded_.size(); ++r) {
    const int a = loaded_[r].first, k = loaded_[r].second;
    const double term = 0.5 * (load_now_[r] + load_new_[r]) * (x_[k][a] - old_loaded_[r]);
    work += term;
    if (work_terms_) work_terms_->push_back(term);
  }
  std::swap(load_now_, load_new_);
  external_work_ += work;

  time_ = t_new;
  ++steps_;
}

void set_wall_terms(EnergyLedger& e, const RigidWalls& walls) {
  const WallEnergies w = walls.energies();
  e.contact_energy = w.contact;
  e.friction_dissipation = w.friction;
  e.wall_kinetic = w.kinetic;
  e.wall_spring = w.spring;
  e.wall_work = w.work;
  e.external_work += w.work;
}

double ledger_triangle_energy(const Lattice& lat, bool triangle_energy, int e, const double* u,
                              const double* v, const double* phi) {
  return triangle_energy ? triangle_corotated_energy(lat.elements, lat.nodes, e, u, v, phi)
                         : triangle_linear_energy(lat.elements, lat.nodes, e, u, v, phi);
}

LedgerEnergies ExplicitDynamics::ledger_energies_now(bool kinetic) const {
  if (kinetic) form_velocities();
  LedgerSums sums;
  add_ledger_terms(sums, lat_, triangle_energy_, fracture_, {x_[0], x_[1], x_[2]},
                   {vel_[0].data(), vel_[1].data(), vel_[2].data()},
                   {fint_[0].data(), fint_[1].data(), fint_[2].data()},
                   kinetic ? damping_dissipated() : nullptr, {.kinetic = kinetic});
  return ledger_energies(sums, triangle_energy_);
}

// Also inside a step (the break's drop of the elastic term), where the velocities are not
// formed; neither the kinetic nor the damping terms are summed there.
double ExplicitDynamics::elastic_energy() const { return ledger_energies_now(false).elastic; }

EnergyLedger ExplicitDynamics::energy() const {
  EnergyLedger e;
  e.time = time_;
  const LedgerEnergies now = ledger_energies_now();
  e.kinetic_translational = now.kinetic_translational;
  e.kinetic_rotational = now.kinetic_rotational;
  e.elastic = now.elastic;
  e.external_work = external_work_;
  e.fracture_dissipation = fracture_dissipation_;
  e.softening_dissipation = softening_dissipation_;
  e.damping_dissipation = now.damping;
  if (walls_) set_wall_terms(e, *walls_);
  e.initial_total = initial_total_;
  return e;
}

// Every member that step() carries from one step to the next; scratch (old_loaded_,
// old_driven_) is rewritten before it is read and is left out.
void ExplicitDynamics::save_state(StateWriter& out) const {
  static const char* dof[3] = {"u", "v", "phi"};
  out.put("dynamics.time", time_);
  out.put("dynamics.steps", steps_);
  out.put("dynamics.dt", dt_);
  out.put("dynamics.lean", lean_);
  out.put("dynamics.velocities_current", velocities_current_);
  for (int k = 0; k < 3; ++k) {
    const std::string d = dof[k];
    out.put("dynamics.velocity." + d, vel_[k]);
    out.put("dynamics.drift." + d, drift_[k]);
    out.put("dynamics.acceleration." + d, acc_[k]);
    out.put("dynamics.acceleration_previous." + d, acc_prev_[k]);
    out.put("dynamics.internal_force." + d, fint_[k]);
    // The full form uses fint_other_ only inside a step (the forces before a break): across
    // steps it holds nothing a continuation reads, and it is left empty.
    out.put("dynamics.internal_force_other." + d, lean_ ? fint_other_[k] : std::vector<double>{});
    out.put("dynamics.external_force." + d, fext_[k]);
    out.put("dynamics.external_force_new." + d, fext_new_[k]);
  }
  out.put("dynamics.damping_dissipation.node", damping_);
  out.put("dynamics.reactions", reaction_);
  out.put("dynamics.load_now", load_now_);
  out.put("dynamics.load_new", load_new_);
  out.put("dynamics.fracture_dissipation", fracture_dissipation_);
  out.put("dynamics.softening_dissipation", softening_dissipation_);
  out.put("dynamics.external_work", external_work_);
  out.put("dynamics.initial_total", initial_total_);
}

void ExplicitDynamics::restore_state(const StateReader& in) {
  static const char* dof[3] = {"u", "v", "phi"};
  if (in.get_double("dynamics.dt") != dt_ || in.get_bool("dynamics.lean") != lean_)
    throw InputError(in.source() +
                     ": the checkpoint's time step or integrator form differs from this run's "
                     "(the checkpoint belongs to another deck)");
  time_ = in.get_double("dynamics.time");
  steps_ = in.get_long("dynamics.steps");
  velocities_current_ = in.get_bool("dynamics.velocities_current");
  for (int k = 0; k < 3; ++k) {
    const std::string d = dof[k];
    in.get("dynamics.velocity." + d, vel_[k], static_cast<long>(vel_[k].size()));
    in.get("dynamics.drift." + d, drift_[k], static_cast<long>(drift_[k].size()));
    in.get("dynamics.acceleration." + d, acc_[k], static_cast<long>(acc_[k].size()));
    in.get("dynamics.acceleration_previous." + d, acc_prev_[k],
           static_cast<long>(acc_prev_[k].size()));
    in.get("dynamics.internal_force." + d, fint_[k], static_cast<long>(fint_[k].size()));
    if (lean_) {
      in.get("dynamics.internal_force_other." + d, fint_other_[k],
             static_cast<long>(fint_other_[k].size()));
    } else {  // scratch of the full form: empty, or (files of before) one value per point
      std::vector<double> scratch;
      in.get("dynamics.internal_force_other." + d, scratch);
      if (!scratch.empty() && scratch.size() != fint_other_[k].size())
        throw InputError(in.source() + ": checkpoint record 'dynamics.internal_force_other." + d +
                         "' holds " + std::to_string(scratch.size()) +
                         " values, not one per point");
    }
    in.get("dynamics.external_force." + d, fext_[k], static_cast<long>(fext_[k].size()));
    in.get("dynamics.external_force_new." + d, fext_new_[k],
           static_cast<long>(fext_new_[k].size()));
  }
  in.get("dynamics.damping_dissipation.node", damping_, static_cast<long>(damping_.size()));
  in.get("dynamics.reactions", reaction_, static_cast<long>(reaction_.size()));
  in.get("dynamics.load_now", load_now_, static_cast<long>(load_now_.size()));
  in.get("dynamics.load_new", load_new_, static_cast<long>(load_new_.size()));
  fracture_dissipation_ = in.get_double("dynamics.fracture_dissipation");
  softening_dissipation_ = in.get_double("dynamics.softening_dissipation");
  external_work_ = in.get_double("dynamics.external_work");
  initial_total_ = in.get_double("dynamics.initial_total");
}

}  // namespace lsma
