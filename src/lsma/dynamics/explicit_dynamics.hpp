// Explicit dynamics of the lattice: Beeman integration (docs/model.md §7, paper Eq. 22) of u, v and
// phi with lumped mass and rotational inertia,
//   x(t+dt) = x(t) + v(t) dt + (4 a(t) - a(t-dt)) dt^2 / 6
//   v(t+dt) = v(t) + (2 a(t+dt) + 5 a(t) - a(t-dt)) dt / 6,
// a = f / m for u, v and a = M / J for phi. Mass-proportional damping f_d = -alpha m v
// needs v(t+dt) before it is known: it is evaluated with the predictor
//   v_p = v(t) + (3 a(t) - a(t-dt)) dt / 2.
// Without damping or fracture the same scheme runs in its lean form: with the drift velocity
//   w(t) = v(t) + (4 a(t) - a(t-dt)) dt / 6,
// Beeman's two updates are exactly  x(t+dt) = x(t) + w(t) dt,  w(t+dt) = w(t) + a(t+dt) dt,
// and v(t+dt) = w(t+dt) - 2/3 a(t+dt) dt + 1/6 a(t) dt is formed only when asked for (from
// this and the previous step's forces). Same positions and velocities up to round-off; per
// DOF the position pass reads 2 arrays instead of 4, the velocity pass reads 2 and writes 1
// instead of 4 and 3 (plus 1/m) (docs/dynamics.md, docs/performance.md).
// Loads scale with time functions; node sets can follow prescribed displacement or velocity
// histories. The energy ledger (kinetic, elastic, external work, damping) is kept as the run
// goes. Setup (time step, masks, load lists) happens once; step() only reads prepared data.
#pragma once

#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "lsma/bc/histories.hpp"
#include "lsma/bc/rigid_wall.hpp"
#include "lsma/core/state_archive.hpp"
#include "lsma/dynamics/ledger_sums.hpp"
#include "lsma/dynamics/stable_time_step.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_forces.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

class Fracture;  // fracture/fracture.hpp

/// Which spring forces drive the motion: the linear springs on global displacement
/// differences (exact small-displacement model, the paper's), or an objective construction
/// for large rotations (docs/large_deformation.md): node frames, or element co-rotation
/// (serial for now; needs the lattice's triangle blocks, lat.elements). The energy ledger's elastic
/// term is -1/2 f . d for the linear springs (exact), and the energy of the co-rotated
/// triangles for the objective forces where lat.elements holds their blocks
/// (element_corotated_energy: objective, >= 0; the node-frame forces derive from no potential,
/// so their ledger closes to second order in the strain, docs/fracture.md §3).
enum class SpringForceModel { linear, node_frame, element_corotated };

struct DynamicsOptions {
  double dt = 0.0;            // [s]; 0 = dt_safety * the stable limit
  double dt_safety = 0.0;     // fraction of the stable limit when dt = 0; 0 = default_dt_safety
  double mass_damping = 0.0;  // alpha [1/s] of f_d = -alpha m v (and -alpha J omega)
  SpringForceModel forces = SpringForceModel::linear;
  NodeFrame frame = NodeFrame::chords;  // for node_frame forces
  /// Spring breaking (fracture/): a break pass after the positions of every step, contact
  /// of broken springs, and the released energy in the ledger. Not owned.
  Fracture* fracture = nullptr;
  /// Rigid walls in penalty contact (bc/rigid_wall.hpp): their contact forces act on the
  /// lattice as applied forces, the stable time step counts their penalty, and their terms
  /// enter the ledger. Not owned.
  RigidWalls* walls = nullptr;
  /// Keep Beeman's state (v, a, a_prev) also where the lean form would do (no damping, no
  /// fracture); tests compare the two forms.
  bool full_beeman_state = false;
  /// Called in every step after the positions (the driven DOFs' included) and before the
  /// forces at them: a distributed run's halo exchange writes its ghosts' positions here
  /// (parallel/distributed_run.hpp). Not called at construction: the initial positions are
  /// the lattice's own, on every rank alike, and a driven DOF starts where it is (d(0)).
  /// Empty: nothing is called.
  std::function<void()> after_positions;
  /// The overlap of that exchange with the forces: when set, the step computes the forces of
  /// every node while the exchange is under way (after_positions started it), then calls
  /// finish_positions (the ghosts' positions arrive) and computes again the forces of the
  /// nodes in `overlap_nodes` (those that read a ghost), with the bits of one pass over the
  /// final positions: each node's force reads only its own springs' ends (and frame). The
  /// linear and node-frame forces only (InternalError with element co-rotation). Not owned.
  std::function<void()> finish_positions;
  const std::vector<int>* overlap_nodes = nullptr;
  /// When set, every step appends the terms of its external work, in the order it adds them
  /// (the driven DOFs in driven_dofs() order, then the loaded DOFs in loaded_dofs() order), so
  /// that a distributed run can add the terms of all ranks in one process's order. Not owned.
  std::vector<double>* work_terms = nullptr;
  /// With fracture, called in every step after the break pass with whether this lattice broke
  /// a spring by its strain, and returning whether any piece of the body did: a distributed
  /// run's collective (one process restarts Beeman's history at every changed force once a
  /// spring broke anywhere, also where softening alone changed it). Empty: this lattice's own.
  std::function<bool(bool)> any_spring_broke;
};

/// Energies at one time [J]. balance = kinetic + elastic + damping + fracture - external -
/// initial total; it stays at round-off plus the integrator's O(dt^2) error (and, after
/// breakage, the work of the non-symmetric part of the remaining springs' blocks: the
/// lattice is then no longer exactly conservative, docs/fracture.md).
/// fracture_dissipation: the elastic energy released when springs break: the energies of the
/// triangles a step's breaks release (co-rotated triangle energy), or for the linear springs the
/// drop of -1/2 f . d between the forces with and without the springs broken in a step. A broken
/// spring's contact starts at zero energy (fracture/contact.hpp), so neither ever decreases.
/// softening_dissipation: what the softening triangles' damage dissipated, the sum over the
/// steps of (omega_after - omega_before) times each triangle's undamaged energy
/// (fracture/softening.hpp); it is the fracture energy G_F times the crack area.
/// Rigid walls (bc/rigid_wall.hpp): contact_energy, the penalty energy stored at the points in
/// contact (normal and tangential springs); friction_dissipation, the Coulomb slip's (never
/// decreasing); wall_kinetic and wall_spring, the free walls' kinetic and ground-spring
/// energies; wall_work, the work of the prescribed walls on the body (integral F . dX), a part
/// of external_work.
struct EnergyLedger {
  double time = 0;
  double kinetic_translational = 0, kinetic_rotational = 0, elastic = 0;
  double external_work = 0;  // loads and prescribed motions (reactions)
  double damping_dissipation = 0;
  double fracture_dissipation = 0;
  double softening_dissipation = 0;  // dissipated by the softening triangles' damage
  double contact_energy = 0, friction_dissipation = 0;  // rigid walls
  double wall_kinetic = 0, wall_spring = 0;             // free rigid walls
  double wall_work = 0;  // prescribed rigid walls' work, included in external_work
  double initial_total = 0;
  double total() const {
    return kinetic_translational + kinetic_rotational + elastic + contact_energy + wall_kinetic +
           wall_spring;
  }
  double balance() const {
    return total() + damping_dissipation + fracture_dissipation + softening_dissipation +
           friction_dissipation - external_work - initial_total;
  }
};

/// Sets the walls' terms of a ledger (contact energy, friction, the free walls' kinetic and
/// spring energies, the prescribed walls' work) and adds their work to external_work.
void set_wall_terms(EnergyLedger& e, const RigidWalls& walls);

/// The energy of triangle e that the ledger's fracture and softening terms count for the
/// stiffness it gives up (undamaged, >= 0): co-rotated with `triangle_energy`, else linear.
double ledger_triangle_energy(const Lattice& lat, bool triangle_energy, int e, const double* u,
                              const double* v, const double* phi);

class ExplicitDynamics {
 public:
  /// Takes the lattice's current u, v, phi as the initial state, at rest (set_velocity
  /// changes that before the first step). Throws InputError if options.dt exceeds the
  /// stable limit (the message gives the limit) or a node has no mass.
  ExplicitDynamics(Lattice& lat, std::vector<TimedLoad> loads,
                   std::vector<PrescribedMotion> motions, DynamicsOptions options);

  /// Initial velocity of one DOF (0 u, 1 v, 2 phi); ignored after the first step.
  void set_velocity(int node, int dof, double value);
  void step();

  double time() const { return time_; }
  /// Whether the ledger's elastic energy is the triangles' (dynamics/ledger_sums.hpp).
  bool triangle_energy() const { return triangle_energy_; }
  long step_count() const { return steps_; }
  double dt() const { return dt_; }
  const TimeStepBound& bound() const { return bound_; }
  EnergyLedger energy() const;
  /// Velocities of one DOF at the current time. In the lean form they are formed on demand:
  /// fetch them again after each step() (the reference stays valid, its contents go stale).
  const std::vector<double>& velocity(int dof) const;
  /// The full form's velocity array of one DOF, writable between steps and inside them: a
  /// distributed run's halo exchange writes its ghosts' entries there (after the positions,
  /// before the break pass reads them for a rate law). InternalError in the lean form.
  double* exchanged_velocity(int dof);
  const std::vector<double>& internal_force(int dof) const { return fint_[dof]; }
  /// What the mass damping has dissipated so far at each node, all its DOFs [J]; null without
  /// damping. The ledger's damping term is their exact sum (dynamics/ledger_sums.hpp).
  const double* damping_dissipated() const { return damping_.empty() ? nullptr : damping_.data(); }
  /// The force each driven DOF's history exerts on it at the current time,
  /// R = m a - f_int - f_ext (the reactions the external work integrates), written into
  /// out[dof][node] (resized to n, zero at the DOFs no history drives).
  void reactions(std::array<std::vector<double>, 3>& out) const;
  /// The rigid walls (null without them): their forces on the body and their motion.
  const RigidWalls* walls() const { return walls_; }

  /// The (node, DOF) pairs the motions drive, in the order step() adds their work: each pair
  /// once, where a motion first names it (a later motion of the same DOF takes it over in
  /// place); phi is left out where it is no DOF (nd = 2). Restricting the motions to a subset
  /// of the nodes, in the same order, restricts this list in the same order.
  static std::vector<std::pair<int, int>> driven_dofs(int n, int nd,
                                                      const std::vector<PrescribedMotion>& motions);
  /// The (node, DOF) pairs the loads act on, in the order step() adds their work.
  static std::vector<std::pair<int, int>> loaded_dofs(int n, int nd,
                                                      const std::vector<TimedLoad>& loads);
  /// The time step the options ask for on a lattice with the bound `bound`: options.dt, or
  /// dt_safety (default_dt_safety) times the limit. Throws InputError if options.dt exceeds
  /// the limit or the options are contradictory.
  static double time_step(const TimeStepBound& bound, const DynamicsOptions& options);

  /// What a continuation needs (core/state_archive.hpp, records "dynamics.*"): time, step
  /// count, Beeman's arrays, the forces, the supports' reactions and the ledger's sums.
  /// restore_state takes a state saved by an integrator built the same way (same lattice,
  /// loads, motions and options) right after its construction; the lattice's arrays (u, v,
  /// phi, the springs' blocks and states), the fracture and the walls are restored by their
  /// owners. The continuation then takes the same steps, bit for bit.
  void save_state(StateWriter& out) const;
  void restore_state(const StateReader& in);

 private:
  struct Driven {
    int node, dof, motion;
    double start;  // d(0)
  };
  void start();
  double prescribed_value(const Driven& d, double t) const;
  void external_forces(double t, std::array<std::vector<double>, 3>& f,
                       std::vector<double>& load_values);
  void forces_at_current_position();
  void spring_forces_at_current_position();
  double elastic_energy() const;
  // The ledger's energies of the whole lattice now (dynamics/ledger_sums.hpp).
  LedgerEnergies ledger_energies_now(bool kinetic = true) const;
  void restart_after_break(bool jump);
  double reaction(const Driven& d, double acceleration) const;
  template <int ND>
  void move();
  template <int ND, bool Loads, bool Damping>
  void accelerate();
  template <int ND>
  void drift();
  template <int ND, bool Loads>
  void kick();
  void form_velocities() const;

  Lattice& lat_;
  std::vector<TimedLoad> loads_;
  std::vector<PrescribedMotion> motions_;
  std::vector<Driven> driven_;
  std::vector<char> is_driven_;  // length 3n
  TimeStepBound bound_;
  double dt_ = 0, alpha_ = 0, time_ = 0;
  long steps_ = 0;
  int nd_ = 3;
  SpringForceKernel kernel_;
  SpringForceModel force_model_ = SpringForceModel::linear;
  NodeFrameForceKernel frame_kernel_;
  const ElementBlocks* elements_ = nullptr;
  Fracture* fracture_ = nullptr;
  RigidWalls* walls_ = nullptr;
  std::vector<std::pair<int, int>> wall_dofs_;  // (node, dof) that some wall may push
  bool triangle_energy_ = false;  // elastic energy from the co-rotated triangles (see .cpp)
  std::function<void()> after_positions_, finish_positions_;
  const std::vector<int>* overlap_nodes_ = nullptr;
  std::vector<double>* work_terms_ = nullptr;
  std::function<bool(bool)> any_spring_broke_;
  std::array<double*, 3> x_{};
  std::array<const double*, 3> m_{};
  std::vector<double> inv_mass_, inv_inertia_;  // 1/m and 1/J, set up once
  std::array<const double*, 3> inv_m_{};
  // With damping, per node: what its damping has dissipated so far [J] (accelerate()); the
  // ledger's damping term is their exact sum.
  std::vector<double> damping_;
  // The lean form (no damping, no fracture): drift_ holds w, acc_ and acc_prev_ stay empty,
  // vel_ of the free DOFs is formed from w and the forces when asked for.
  bool lean_ = false;
  mutable bool velocities_current_ = true;
  std::array<std::vector<double>, 3> drift_;
  mutable std::array<std::vector<double>, 3> vel_;
  std::array<std::vector<double>, 3> acc_, acc_prev_, fint_, fext_, fext_new_;
  // The second internal-force buffer: with fracture, the forces after a step's breaks; in the
  // lean form, the previous step's forces (for v).
  std::array<std::vector<double>, 3> fint_other_;
  std::vector<double> reaction_;                 // per driven DOF, at the current time
  std::vector<std::pair<int, int>> loaded_;      // (node, dof) that some load acts on
  std::vector<double> old_loaded_, old_driven_;  // positions at the start of a step
  // The loads alone (no wall contact) at loaded_, now and at the step's end, for their work.
  std::vector<double> load_now_, load_new_;
  double fracture_dissipation_ = 0, softening_dissipation_ = 0;
  double external_work_ = 0, initial_total_ = 0;
};

}  // namespace lsma
