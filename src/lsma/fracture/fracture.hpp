// Fracture of the lattice during explicit dynamics: the break pass, the release of the
// broken springs' triangles, the contact of broken springs and the broken-spring log,
// together (ExplicitDynamics holds a pointer to one).
//
// Why a broken spring releases its triangles. A spring's block is the sum of its two
// triangles' blocks, S_ij = -(K^e1_ij + K^e2_ij), and it is not symmetric (S_ji = S_ij^T).
// Dropping one spring from the difference form f_i = sum_j S_ij (d_j - d_i) leaves a
// stiffness whose diagonal blocks are no longer symmetric: the lattice stops being
// conservative, its internal forces no longer sum to zero, and its elastic energy depends on
// the absolute displacement -- in a bar pulled apart the energy balance missed by several
// times the work done (docs/fracture.md). So when a spring breaks, the triangles on both
// sides of it (those still intact) give up their whole stiffness: their blocks are
// subtracted from their three springs. The remaining stiffness is the FE assembly of the
// intact triangles: symmetric, positive semi-definite, free of rigid-motion forces, with
// forces that sum to zero and an energy balance that closes; the energy released is
// 1/2 d_e^T K_e d_e >= 0 per triangle. A spring left without triangles carries nothing and
// is logged as "released". The crack is a band one triangle wide.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "lsma/fracture/break_event.hpp"
#include "lsma/fracture/break_pass.hpp"
#include "lsma/fracture/contact.hpp"
#include "lsma/fracture/softening.hpp"
#include "lsma/fracture/strength.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct FractureOptions {
  StrengthOptions strength;
  StrainMeasure measure = StrainMeasure::normal;
  bool contact = true;  // broken springs resist interpenetration
  /// Release the broken springs' triangles (see above). false = drop the spring alone, the
  /// paper's literal reading: kept only to show what it costs (tests, docs/fracture.md).
  bool release_triangles = true;
  /// Softening of the triangles of regions with a tensile strength and a fracture energy
  /// (fracture/softening.hpp), one law per mesh region; empty: no softening.
  std::vector<SofteningLaw> softening_by_region;
};

class Fracture {
 public:
  /// The lattice must be the one mapped from mesh, intact, with its triangle blocks
  /// (lat.elements: mapping/element_blocks.hpp, add_element_blocks). The Born model is
  /// refused (InputError): its blocks are not the sum of triangle blocks, so there is nothing
  /// consistent to release. The fracture reads the triangles' blocks from lat.elements
  /// (their broken flags are not kept up to date): the lattice must outlive it.
  Fracture(const Lattice& lat, const TriMesh& mesh, const FractureOptions& options);
  /// The same with the springs' critical strains given (one per spring of lat) instead of
  /// drawn from options.strength: a rank's piece of a distributed run takes the whole
  /// lattice's, cut to its springs (a Weibull strength is drawn per global spring id).
  /// principal_mesh: where the principal measure of a lattice without phi finds each spring's
  /// triangles for its rotation (BreakPass), if not in `mesh`: a rank's piece holds springs
  /// between two ghosts whose second triangle has no owned corner.
  Fracture(const Lattice& lat, const TriMesh& mesh, std::vector<double> critical_strain,
           const FractureOptions& options, const TriMesh* principal_mesh = nullptr);

  /// Breaks what passes its threshold (see BreakPass), releases the triangles on both sides
  /// of each broken spring, and hands the broken springs to the contact; then raises the
  /// damage of the softening triangles (their blocks scaled by 1 - omega in their springs; a
  /// triangle at omega = 1 is released). Returns the number of changes: springs broken by
  /// their strain plus triangles whose damage grew (released springs are logged, not counted).
  /// (vu, vv): the nodes' velocities, for the strain rate of softening materials with a rate
  /// law (fracture/dynamic_increase.hpp); null: their static strength.
  int break_pass(Lattice& lat, const double* u, const double* v, const double* phi, double time,
                 long step, const double* vu = nullptr, const double* vv = nullptr);
  /// The softening part of a break_pass in which no spring broke, with the damage steps and
  /// the triangles' softening states given instead of found by the update (a distributed
  /// run's shadow takes them from the ranks that decide the triangles). `steps` in increasing
  /// triangle id, states[k] the state triangle steps[k].triangle reached; (u, v, phi) are read
  /// only at the corners of the triangles released (omega = 1: the log and the contact of the
  /// springs they release). last_damaged() then holds `steps`, as break_pass leaves it.
  void apply_damage(Lattice& lat, const std::vector<DamageStep>& steps,
                    const std::vector<TriangleSofteningState>& states, const double* u,
                    const double* v, const double* phi, double time, long step);
  /// The sequentially linear analysis's events (statics/sequentially_linear.hpp), one at a
  /// time and at its own threshold instead of the pass over all springs:
  /// spring s breaks (strain passed threshold at the event) and its triangles are released
  /// (last_released() lists them) ...
  void break_spring(Lattice& lat, int s, const double* u, const double* v, const double* phi,
                    double strain, double threshold, double load_factor, long event);
  /// ... or triangle e's damage rises to omega > its damage (released at omega = 1);
  /// last_damaged() holds the one step. (u, v, phi) only feed the log of released springs.
  void raise_damage(Lattice& lat, int e, double omega, const double* u, const double* v,
                    const double* phi, double load_factor, long event);
  /// Adds the contact forces of broken springs in compression (no-op without contact).
  void add_contact_forces(const Lattice& lat, const double* u, const double* v, double* fu,
                          double* fv) {
    if (contact_on_) contact_.add_forces(lat, u, v, fu, fv);
  }
  const BrokenSpringContact& contact() const { return contact_; }
  const BreakPass& pass() const { return pass_; }
  const std::vector<BreakEvent>& log() const { return log_; }
  /// Triangles that gave up their stiffness.
  const std::vector<std::uint8_t>& released_triangles() const { return released_; }
  /// The triangles released by the last break_pass because a spring broke, in the order they
  /// were released, each with the fraction 1 - omega of its stiffness it still had.
  const std::vector<std::pair<int, double>>& last_released() const { return last_released_; }
  /// Springs broken by their strain in the last break_pass (their release is a jump of the
  /// forces; softening changes them continuously).
  int last_broken() const { return last_broken_; }
  /// The softening triangles whose damage grew in the last break_pass (to 1: released).
  const std::vector<DamageStep>& last_damaged() const { return last_damaged_; }
  /// Per triangle, the fraction of its stiffness left in the springs: 1 - omega, 0 released.
  const std::vector<double>& triangle_weights() const { return weight_; }
  /// The softening state (nullptr without softening materials).
  const TriangleSoftening* softening() const { return softening_ ? &*softening_ : nullptr; }
  /// Whether broken springs release their triangles (FractureOptions::release_triangles).
  bool releases_triangles() const { return release_; }
  /// What a continuation needs (records "fracture.*", "contact.*", "softening.*"): the
  /// break log, the released triangles and their weights, the springs' live triangles, the
  /// contact and the softening state. restore_state on a Fracture built from the same
  /// intact lattice and options; the lattice's own arrays are the caller's to restore.
  void save_state(StateWriter& out) const;
  void restore_state(const StateReader& in);

 private:
  void release_triangle(Lattice& lat, int e, const double* u, const double* v, const double* phi,
                        double time, long step, bool by_softening);
  void damage_triangle(Lattice& lat, int e, double before, double after);
  void take_damage_steps(Lattice& lat, const double* u, const double* v, const double* phi,
                         double time, long step);
  void reweigh_frames(Lattice& lat) const;
  BreakPass pass_;
  BrokenSpringContact contact_;
  bool contact_on_ = true;
  bool release_ = true;
  std::vector<BreakEvent> log_;
  const ElementBlocks& elements_;  // lat.elements: each triangle's blocks and springs (read only)
  std::vector<std::array<int, 2>> spring_tris_;        // up to two triangles per spring (-1: none)
  std::vector<std::uint8_t> released_;                 // per triangle
  std::vector<std::pair<int, double>> last_released_;  // by the last break_pass's breaks
  std::vector<DamageStep> last_damaged_;
  int last_broken_ = 0;         // by the last break_pass's softening
  std::vector<double> weight_;  // per triangle: 1 - omega, 0 released
  std::optional<TriangleSoftening> softening_;
  std::vector<int> live_tris_;      // per spring: triangles not yet released
  std::vector<double> intact_k_n_;  // per spring: normal stiffness before any release, for contact
};

}  // namespace lsma
