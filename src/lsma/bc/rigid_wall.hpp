// Rigid walls and platens in penalty contact with lattice points (docs/dynamics.md, "Rigid
// walls"). A wall is a half-plane (a point a of its face and the unit normal n pointing out of
// the wall, towards the body) or a segment from a to b whose normal is the left normal of
// a -> b, n = (-(b - a)_y, (b - a)_x) / |b - a|. It moves rigidly (translation only) by X(t):
// prescribed by a history, or free with a mass M and a spring k_g to its start position.
//
// Normal contact. A candidate point p (reference position plus displacement) penetrates by
//   g = -(p - a - X) . n   (for a segment: only while its projection lies on [a, b]),
// and feels f_n = k g along n while g > 0, from the potential psi_n = 1/2 k g^2 (zero at
// first touch, forces minus its gradient). k = stiffness * l_p is the wall's penalty per
// unit length times the point's tributary length along the wall, l_p = 1/2 sum |e . t| over
// the mesh boundary edges e at p (t the wall's tangent), so that a uniform penetration gives
// a uniform pressure stiffness * g / thickness, corners included.
//
// Coulomb friction by a regularised stick-slip: the tangential offset e = s - s0 of the
// tangential coordinate s = (p - a - X) . t from its anchor s0 (set to s at first touch) is an
// elastic spring of stiffness k (the normal penalty), returned onto |k e| <= mu f_n after each
// step: where |k e_trial| > mu f_n the anchor moves, s0 = s - sign(e_trial) mu f_n / k, and the
// slip dissipates mu f_n |delta s0| (>= 0). psi_t = 1/2 k e^2 is stored contact energy.
//
// Newton's third law: the wall takes minus the forces on its points. A prescribed wall does
// the external work  integral F . dX  (F = sum of the contact forces on the body,
// trapezoid over each step); a free wall moves by M A = -F - k_g X, integrated by Beeman's
// scheme as the lattice (docs/model.md §7, without damping), and keeps its kinetic energy
// 1/2 M |V|^2 and its spring's 1/2 k_g |X|^2.
//
// Protocol per time step: move(t + dt) (positions of the walls at the new time), add_forces()
// at the lattice's new positions (a trial: calling it again at the same positions gives the
// same forces), then commit() (friction anchors, dissipation, the free walls' velocities, the
// prescribed walls' work). Serial over the candidate points, in a fixed order: deterministic.
//
// Distributed (parallel/distributed_run.hpp): every rank holds every wall and every candidate.
// A rank forms the trial only at the candidates it owns (RigidWall::local), an exchange
// (set_exchange) gives every rank the others' trials, and each rank then sums the walls' forces
// over all candidates in their order, as one process does: the walls' motion, energies and
// records are one process's on every rank, and each rank applies the contact forces to its
// own points.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lsma/bc/histories.hpp"
#include "lsma/bc/time_function.hpp"
#include "lsma/core/state_archive.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct RigidWall {
  std::string name;
  bool segment = false;
  std::array<double, 2> a{}, b{};  // half-plane: a point of the face (a); segment: a -> b [m]
  std::array<double, 2> normal{};  // unit, out of the wall towards the body
  double stiffness = 0;            // penalty per unit length of contact [N/m^2]
  double friction = 0;             // Coulomb coefficient mu
  // Motion: prescribed (free = false), X(t) = amplitude (fn(t) - fn(0)) for a displacement
  // history, amplitude * integral_0^t fn for a velocity history; or free with a mass.
  bool free = false;
  MotionKind kind = MotionKind::velocity;
  std::array<double, 2> amplitude{};  // [m] or [m/s]
  TimeFunction fn;
  double mass = 0;                           // free: [kg]
  double ground_stiffness = 0;               // free: [N/m], spring to the start position
  std::array<double, 2> initial_velocity{};  // free: V(0) [m/s]
  // Contact candidates: lattice points and their penalty k = stiffness * tributary length [N/m].
  std::vector<int> nodes;
  std::vector<double> k;
  // A distributed run's walls (parallel/distributed_run.hpp): per candidate its index in the
  // rank's local lattice where the rank owns the point, else -1. Empty: the candidates are the
  // points of the lattice the walls act on (one process).
  std::vector<int> local;

  std::array<double, 2> tangent() const { return {-normal[1], normal[0]}; }
};

/// The candidates of a wall: the mesh boundary points (of `set` if not null) with a tributary
/// length l_p > 0 along the wall's tangent, and k = stiffness * l_p. Returns their count.
int assign_contact_points(RigidWall& wall, const TriMesh& mesh, const std::vector<int>* set);

/// The ledger's terms of all walls [J].
struct WallEnergies {
  double contact = 0;   // sum of psi_n + psi_t of the points in contact
  double friction = 0;  // accumulated slip dissipation, never decreasing
  double kinetic = 0;   // free walls: 1/2 M |V|^2
  double spring = 0;    // free walls: 1/2 k_g |X|^2
  double work = 0;      // prescribed walls: accumulated integral F . dX on the body
};

class RigidWalls {
 public:
  RigidWalls() = default;
  explicit RigidWalls(std::vector<RigidWall> walls);

  bool empty() const { return walls_.empty(); }
  int size() const { return static_cast<int>(walls_.size()); }
  const RigidWall& wall(int w) const { return walls_[w]; }
  /// The index of the wall named `name`, -1 if none.
  int find(const std::string& name) const;

  /// Gershgorin terms of the contact stiffness for the stable time step
  /// (dynamics/stable_time_step.hpp): adds to lambda_rows[3 a + k] (k = 0, 1) the rows of each
  /// candidate point, (k_n + k_t) / m_a plus, for a free wall, the coupling
  /// (k_n + k_t) / sqrt(m_a M); returns the largest free-wall row
  /// (sum (k_n + k_t) + k_g) / M + sum (k_n + k_t) / sqrt(m_a M) (0 without free walls).
  /// k_t = k where mu > 0, else 0.
  double add_stiffness_bounds(const Lattice& lat, std::vector<double>& lambda_rows) const;

  /// At t = 0: the walls at their start, at rest (a velocity history starts with fn(0)).
  void start(double dt);
  /// Moves every wall to time t = the previous time + dt.
  void move(double t);
  /// Adds the contact forces at displacements (u, v) to fu, fv (a trial, see the header).
  void add_forces(const Lattice& lat, const double* u, const double* v, double* fu, double* fv);

  /// The index of wall w's candidate i in the lattice the walls act on; -1 where another rank
  /// owns the point (RigidWall::local).
  int local_node(int w, std::size_t i) const {
    const RigidWall& wall = walls_[w];
    return wall.local.empty() ? wall.nodes[i] : wall.local[i];
  }
  /// The values of one candidate's trial that an exchange carries.
  static constexpr int trial_values = 6;  // in contact, anchor, energy, slip work, fx, fy
  /// Called inside every add_forces with the trials of all walls' candidates (walls in order,
  /// candidates in order, trial_values each), formed at the candidates this rank holds
  /// (local_node >= 0); it must fill in the others. Every rank calls it alike.
  using Exchange = std::function<void(std::vector<double>& trials)>;
  void set_exchange(Exchange exchange) { exchange_ = std::move(exchange); }
  /// Accepts the last add_forces: friction anchors and dissipation, the free walls' Beeman
  /// velocity update (first call: their start accelerations), the prescribed walls' work.
  void commit();

  /// The force of wall w on the body (sum of its contact forces on the points) at the last
  /// add_forces [N]; the wall takes minus this.
  std::array<double, 2> force_on_body(int w) const { return state_[w].force; }
  /// Wall w's displacement X and velocity V [m, m/s].
  std::array<double, 2> displacement(int w) const { return state_[w].x; }
  std::array<double, 2> velocity(int w) const { return state_[w].v; }
  /// Points of wall w in contact at the last add_forces.
  int in_contact(int w) const { return state_[w].touching; }
  WallEnergies energies() const;
  /// The walls' motion, forces and contact points as a checkpoint holds them (records
  /// "walls.*"); restore_state after start(dt) of walls built from the same deck.
  void save_state(StateWriter& out) const;
  void restore_state(const StateReader& in);

 private:
  struct State {
    std::array<double, 2> x{}, v{}, a{}, a_prev{};  // X, V and Beeman's accelerations
    std::array<double, 2> x_old{};                  // X at the start of the step
    std::array<double, 2> force{}, force_old{};     // on the body, now and at the last commit
    int touching = 0;
  };
  struct Point {  // per wall and candidate
    bool active = false, trial_active = false;
    double s0 = 0, trial_s0 = 0;  // friction anchor, committed and trial
    double energy = 0;            // psi_n + psi_t of the trial
    double slip_work = 0;         // mu f_n |trial_s0 - s0| of the trial
    double fx = 0, fy = 0;        // the trial's force on the point
  };
  std::array<double, 2> prescribed(const RigidWall& w, double t) const;

  std::vector<RigidWall> walls_;
  std::vector<State> state_;
  std::vector<std::vector<Point>> points_;
  double dt_ = 0, time_ = 0;
  bool started_ = false;
  double friction_ = 0, work_ = 0;
  Exchange exchange_;
  std::vector<double> trials_;  // the exchange's scratch
};

}  // namespace lsma
