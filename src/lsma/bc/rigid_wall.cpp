#include "lsma/bc/rigid_wall.hpp"

#include <algorithm>
#include <cmath>

#include "lsma/core/error.hpp"
#include "lsma/mesh/boundary_edges.hpp"

namespace lsma {

int assign_contact_points(RigidWall& wall, const TriMesh& mesh, const std::vector<int>* set) {
  const int n = mesh.n_nodes();
  const auto t = wall.tangent();
  std::vector<double> length(n, 0.0);  // tributary length along the wall's tangent
  for (const auto& e : boundary_edges(mesh)) {
    const double half =
        0.5 * std::abs((mesh.x[e[1]] - mesh.x[e[0]]) * t[0] + (mesh.y[e[1]] - mesh.y[e[0]]) * t[1]);
    length[e[0]] += half;
    length[e[1]] += half;
  }
  std::vector<char> allowed(n, set ? 0 : 1);
  if (set)
    for (int a : *set) allowed[a] = 1;
  wall.nodes.clear();
  wall.k.clear();
  for (int a = 0; a < n; ++a)
    if (allowed[a] && length[a] > 0.0) {
      wall.nodes.push_back(a);
      wall.k.push_back(wall.stiffness * length[a]);
    }
  return static_cast<int>(wall.nodes.size());
}

RigidWalls::RigidWalls(std::vector<RigidWall> walls) : walls_(std::move(walls)) {
  state_.assign(walls_.size(), State{});
  points_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const RigidWall& wall = walls_[w];
    LSMA_REQUIRE(std::abs(std::hypot(wall.normal[0], wall.normal[1]) - 1.0) < 1e-12,
                 "rigid wall: the normal must be a unit vector");
    LSMA_REQUIRE(!wall.free || wall.mass > 0, "rigid wall: a free wall needs a mass > 0");
    LSMA_REQUIRE(wall.nodes.size() == wall.k.size(), "rigid wall: one stiffness per candidate");
    points_[w].assign(wall.nodes.size(), Point{});
  }
}

int RigidWalls::find(const std::string& name) const {
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (walls_[w].name == name) return static_cast<int>(w);
  return -1;
}

double RigidWalls::add_stiffness_bounds(const Lattice& lat,
                                        std::vector<double>& lambda_rows) const {
  double wall_lambda = 0;
  for (std::size_t wi = 0; wi < walls_.size(); ++wi) {
    const RigidWall& w = walls_[wi];
    const double tangential = w.friction > 0 ? 1.0 : 0.0;
    double sum = w.ground_stiffness, coupling = 0;
    for (std::size_t i = 0; i < w.nodes.size(); ++i) {
      const int a = local_node(static_cast<int>(wi), i);
      if (a < 0) continue;
      const double k = (1.0 + tangential) * w.k[i], m = lat.nodes.mass[a];
      if (!(m > 0)) continue;  // a massless point is refused by the time step itself
      double row = k / m;
      if (w.free) {
        row += k / std::sqrt(m * w.mass);
        coupling += k / std::sqrt(m * w.mass);
        sum += k;
      }
      lambda_rows[3 * static_cast<std::size_t>(a)] += row;
      lambda_rows[3 * static_cast<std::size_t>(a) + 1] += row;
    }
    if (w.free) wall_lambda = std::max(wall_lambda, sum / w.mass + coupling);
  }
  return wall_lambda;
}

std::array<double, 2> RigidWalls::prescribed(const RigidWall& w, double t) const {
  const double s = w.kind == MotionKind::velocity ? w.fn.integral(t) : w.fn(t) - w.fn(0.0);
  return {w.amplitude[0] * s, w.amplitude[1] * s};
}

void RigidWalls::start(double dt) {
  dt_ = dt;
  time_ = 0;
  started_ = false;
  friction_ = work_ = 0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const RigidWall& wall = walls_[w];
    State& s = state_[w];
    s = State{};
    if (!wall.free) {
      const auto x1 = prescribed(wall, dt);
      for (int k = 0; k < 2; ++k)
        s.v[k] = wall.kind == MotionKind::velocity ? wall.amplitude[k] * wall.fn(0.0) : x1[k] / dt;
    } else {
      s.v = wall.initial_velocity;
    }
    for (Point& p : points_[w]) p = Point{};
  }
}

void RigidWalls::move(double t) {
  const double dt = dt_, c_x = dt * dt / 6.0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const RigidWall& wall = walls_[w];
    State& s = state_[w];
    s.x_old = s.x;
    if (wall.free) {
      for (int k = 0; k < 2; ++k) s.x[k] += s.v[k] * dt + (4.0 * s.a[k] - s.a_prev[k]) * c_x;
    } else {
      s.x = prescribed(wall, t);
      for (int k = 0; k < 2; ++k)
        s.v[k] = wall.kind == MotionKind::velocity ? wall.amplitude[k] * wall.fn(t)
                                                   : (s.x[k] - s.x_old[k]) / dt;
    }
  }
  time_ = t;
}

void RigidWalls::add_forces(const Lattice& lat, const double* u, const double* v, double* fu,
                            double* fv) {
  const auto& nd = lat.nodes;
  // The trial at each candidate this rank holds, its force added to the point.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const RigidWall& wall = walls_[w];
    const State& s = state_[w];
    const auto n = wall.normal, t = wall.tangent();
    const double ax = wall.a[0] + s.x[0], ay = wall.a[1] + s.x[1];
    const double dx = wall.b[0] - wall.a[0], dy = wall.b[1] - wall.a[1];
    const double len2 = dx * dx + dy * dy;
    for (std::size_t i = 0; i < wall.nodes.size(); ++i) {
      const int p = local_node(static_cast<int>(w), i);
      if (p < 0) continue;
      Point& pt = points_[w][i];
      const double rx = nd.x0[p] + u[p] - ax, ry = nd.y0[p] + v[p] - ay;
      const double g = -(rx * n[0] + ry * n[1]);
      bool in = g > 0;
      if (in && wall.segment) {
        const double q = rx * dx + ry * dy;  // |b - a| times the position along a -> b
        in = q >= 0 && q <= len2;
      }
      pt.trial_active = in;
      pt.energy = pt.slip_work = pt.fx = pt.fy = 0;
      if (!in) continue;
      const double k = wall.k[i], f_n = k * g, sc = rx * t[0] + ry * t[1];
      double e = 0;  // the tangential spring's stretch after the return mapping
      if (wall.friction > 0) {
        const double s0 = pt.active ? pt.s0 : sc, limit = wall.friction * g;  // mu f_n / k
        e = sc - s0;
        pt.trial_s0 = s0;
        if (std::abs(e) > limit) {
          e = std::copysign(limit, e);
          pt.trial_s0 = sc - e;
          pt.slip_work = wall.friction * f_n * std::abs(pt.trial_s0 - s0);
        }
      }
      pt.fx = f_n * n[0] - k * e * t[0];
      pt.fy = f_n * n[1] - k * e * t[1];
      fu[p] += pt.fx;
      fv[p] += pt.fy;
      pt.energy = 0.5 * k * (g * g + e * e);
    }
  }
  // A distributed run: the other ranks' trials.
  if (exchange_) {
    trials_.clear();
    for (const auto& points : points_)
      for (const Point& q : points)
        trials_.insert(trials_.end(),
                       {q.trial_active ? 1.0 : 0.0, q.trial_s0, q.energy, q.slip_work, q.fx, q.fy});
    exchange_(trials_);
    std::size_t at = 0;
    for (auto& points : points_)
      for (Point& q : points) {
        q.trial_active = trials_[at] != 0.0;
        q.trial_s0 = trials_[at + 1];
        q.energy = trials_[at + 2];
        q.slip_work = trials_[at + 3];
        q.fx = trials_[at + 4];
        q.fy = trials_[at + 5];
        at += trial_values;
      }
  }
  // Each wall's force on the body, over all its candidates in their order.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    State& s = state_[w];
    s.force = {0.0, 0.0};
    s.touching = 0;
    for (const Point& pt : points_[w]) {
      if (!pt.trial_active) continue;
      s.force[0] += pt.fx;
      s.force[1] += pt.fy;
      ++s.touching;
    }
  }
}

void RigidWalls::commit() {
  const double dt = dt_;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const RigidWall& wall = walls_[w];
    State& s = state_[w];
    for (Point& pt : points_[w]) {
      friction_ += pt.slip_work;
      pt.active = pt.trial_active;
      pt.s0 = pt.trial_s0;
    }
    if (wall.free) {
      std::array<double, 2> acc;
      for (int k = 0; k < 2; ++k)
        acc[k] = (-s.force[k] - wall.ground_stiffness * s.x[k]) / wall.mass;
      if (!started_) {
        s.a = s.a_prev = acc;  // Beeman's start: a(-dt) = a(0)
      } else {
        for (int k = 0; k < 2; ++k) {
          s.v[k] += (2.0 * acc[k] + 5.0 * s.a[k] - s.a_prev[k]) * (dt / 6.0);
          s.a_prev[k] = s.a[k];
          s.a[k] = acc[k];
        }
      }
    } else if (started_) {
      work_ += 0.5 * ((s.force_old[0] + s.force[0]) * (s.x[0] - s.x_old[0]) +
                      (s.force_old[1] + s.force[1]) * (s.x[1] - s.x_old[1]));
    }
    s.force_old = s.force;
  }
  started_ = true;
}

WallEnergies RigidWalls::energies() const {
  WallEnergies e;
  e.friction = friction_;
  e.work = work_;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (const Point& pt : points_[w]) e.contact += pt.energy;
    const RigidWall& wall = walls_[w];
    const State& s = state_[w];
    if (!wall.free) continue;
    e.kinetic += 0.5 * wall.mass * (s.v[0] * s.v[0] + s.v[1] * s.v[1]);
    e.spring += 0.5 * wall.ground_stiffness * (s.x[0] * s.x[0] + s.x[1] * s.x[1]);
  }
  return e;
}

void RigidWalls::save_state(StateWriter& out) const {
  std::vector<double> motion;  // per wall: x, v, a, a_prev, x_old, force, force_old (2 each)
  std::vector<int> touching;
  for (const State& s : state_) {
    for (const auto* a : {&s.x, &s.v, &s.a, &s.a_prev, &s.x_old, &s.force, &s.force_old})
      motion.insert(motion.end(), a->begin(), a->end());
    touching.push_back(s.touching);
  }
  std::vector<std::uint8_t> flags;  // per point: active, trial_active
  std::vector<double> values;       // per point: s0, trial_s0, energy, slip_work
  for (const auto& points : points_)
    for (const Point& q : points) {
      flags.push_back(q.active);
      flags.push_back(q.trial_active);
      values.insert(values.end(), {q.s0, q.trial_s0, q.energy, q.slip_work});
    }
  out.put("walls.motion", motion);
  out.put("walls.touching", touching);
  out.put("walls.point_flags", flags);
  out.put("walls.point_values", values);
  out.put("walls.time", time_);
  out.put("walls.started", started_);
  out.put("walls.friction", friction_);
  out.put("walls.work", work_);
}

void RigidWalls::restore_state(const StateReader& in) {
  long points = 0;
  for (const auto& p : points_) points += static_cast<long>(p.size());
  std::vector<double> motion, values;
  std::vector<int> touching;
  std::vector<std::uint8_t> flags;
  const long walls = static_cast<long>(state_.size());
  in.get("walls.motion", motion, 14 * walls);
  in.get("walls.touching", touching, walls);
  in.get("walls.point_flags", flags, 2 * points);
  in.get("walls.point_values", values, 4 * points);
  std::size_t at = 0;
  for (std::size_t w = 0; w < state_.size(); ++w) {
    State& s = state_[w];
    for (auto* a : {&s.x, &s.v, &s.a, &s.a_prev, &s.x_old, &s.force, &s.force_old}) {
      (*a)[0] = motion[at++];
      (*a)[1] = motion[at++];
    }
    s.touching = touching[w];
  }
  std::size_t f = 0, v = 0;
  for (auto& pts : points_)
    for (Point& q : pts) {
      q.active = flags[f++] != 0;
      q.trial_active = flags[f++] != 0;
      q.s0 = values[v++];
      q.trial_s0 = values[v++];
      q.energy = values[v++];
      q.slip_work = values[v++];
    }
  time_ = in.get_double("walls.time");
  started_ = in.get_bool("walls.started");
  friction_ = in.get_double("walls.friction");
  work_ = in.get_double("walls.work");
}

}  // namespace lsma
