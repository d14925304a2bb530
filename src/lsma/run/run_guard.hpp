// The runaway guard of a dynamic run: at each output row (the rows of timeseries.csv) it checks
// that the state is still a state of the problem posed, so that a run whose values turned
// non-finite or grew without bound stops there, naming the step, the point and the quantity,
// instead of running to its end and writing NaN probes and energies.
//
// The rules, in the order checked (the first that fails is reported):
//  1. Every point's u, v, phi and velocities are finite, and |u|, |v| <= 1e3 L, L the diagonal
//     of the lattice's reference bounding box (the body's size). The lattice's springs are a
//     small-displacement model (or, with objective forces, one of large rotations of a body
//     that stays in one piece): a point a thousand body sizes away is not a deformation. A
//     body flying free for more than a thousand of its sizes trips the rule too; that is no
//     run lsma is made for. phi is checked for finiteness only: a spinning body's rotation
//     grows without limit legitimately.
//  2. Every term of the energy ledger (dynamics/explicit_dynamics.hpp, EnergyLedger) is finite,
//     and the kinetic energy (translational + rotational), the elastic energy, the total
//     (EnergyLedger::total()) and each dissipation (damping, fracture, softening, friction) is
//     at most 1e6 W in magnitude. W is the run's energy scale, as the ledger check's
//     (dynamics/ledger_check.hpp): the largest |external work| of the rows so far, or the
//     initial total energy when that is larger; the initial energy is the work done when the
//     loading is an initial velocity or displacement field. In exact arithmetic each of these
//     terms is at most W (energy is conserved or dissipated, never made), and the integrator's
//     error keeps them within a few per cent of it (the ledger check bounds the balance by 1 %);
//     six orders of magnitude above W is energy the integration has made: an unstable step
//     (mass damping beyond Beeman's damped stability, docs/deck.md), or loads so large that
//     the doubles overflow. While W = 0 the energy is not compared (at the first row of a
//     ramped load, for instance, the work of step 1 is 0 while the velocity is not): only
//     finiteness and rule 1 apply then.
//
// The guard runs at every output row and costs one pass over the n points and no allocation.
// What it reports is a GuardTrip; the run loop turns it into a RunFailure (core/error.hpp,
// exit 3) after it has kept the last good frame.
#pragma once

#include <optional>
#include <string>

#include "lsma/dynamics/explicit_dynamics.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// Why the guard stopped a run: the step and time of the row, the point (-1 for an energy)
/// with its reference position, the quantity ("u", "velocity of phi", "kinetic energy", ...),
/// its value (NaN or inf when not finite) and the limit it broke (inf for a finiteness rule).
struct GuardTrip {
  long step = 0;
  double time = 0;
  int node = -1;
  double x0 = 0, y0 = 0;  // the point's reference position [m] (node >= 0)
  std::string quantity;
  double value = 0, limit = 0;
  /// "step 120 (t = 1.2e-05 s): u of point 123 at (0.01, 0.02) is 4.1e+03 m, beyond the limit
  /// 2e+03 m (1e3 x the body's size 2 m)"; "... kinetic energy is nan J (not finite)".
  std::string message() const;
};

class RunGuard {
 public:
  /// Runaway limits, as multiples of the body's size and of the energy scale W (see above).
  static constexpr double displacement_factor = 1e3;
  static constexpr double energy_factor = 1e6;

  /// Takes the body's size from the lattice's reference positions (and keeps a reference to
  /// them for the messages: the lattice must outlive the guard).
  explicit RunGuard(const Lattice& lat);

  /// Checks one output row: the ledger e at step `step`, and per point (length n each) the
  /// displacements u, v, rotations phi and velocities vu, vv, vphi; any of the arrays may be
  /// null (not checked: phi and vphi of a model without rotations). Call in time order, every
  /// row: W grows with the rows' external work. Returns the first rule broken, or nothing.
  std::optional<GuardTrip> check(long step, const EnergyLedger& e, const double* u, const double* v,
                                 const double* phi, const double* vu, const double* vv,
                                 const double* vphi);

  /// Whether the points at[0] ... at[n - 1] pass rule 1 (phi and vphi may be null): the
  /// cheap test a distributed run's ranks make on the points they own before any gather.
  bool points_within(const int* at, int n, const double* u, const double* v, const double* phi,
                     const double* vu, const double* vv, const double* vphi) const;

  double body_size() const { return size_; }
  double displacement_limit() const { return displacement_factor * size_; }
  /// W of the rows seen so far [J].
  double energy_scale() const { return scale_; }
  /// The largest |external work| of the rows so far, for a checkpoint (run/checkpoint.hpp),
  /// and restored from one.
  double max_work() const { return max_work_; }
  void restore_max_work(double w) { max_work_ = w; }

 private:
  const double* x0_;
  const double* y0_;
  int n_ = 0;
  double size_ = 0;
  double max_work_ = 0, scale_ = 0;
};

}  // namespace lsma
