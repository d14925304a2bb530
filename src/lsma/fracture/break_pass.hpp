// The break pass (docs/model.md §6): after the positions of a step are known, every intact
// spring whose tensile strain passes its critical strain breaks, permanently. It is separate
// from the force loop: the strains of all springs are evaluated first (in parallel, each
// spring on its own), then the springs above their threshold are broken and logged in
// increasing spring id, so the outcome does not depend on the thread count.
//
// Strain measures, both objective (zero under any rigid rotation with phi = theta):
//  - normal:    eps_n = (l - L0) / L0, l the current chord length |x_j - x_i|;
//  - principal: the largest principal value of the spring's strain tensor in its own frame,
//               [[eps_n, g], [g, 0]]:  eps_1 = eps_n/2 + sqrt(eps_n^2/4 + g^2), with
//               g = eps_ns, the tensor shear strain: the chord's rotation relative to the
//               material around it (for a fibre n, d(theta)/dt = eps_ns + omega). The
//               material's rotation is the mean phi of the ends for models with the angle
//               DOF, the mean rotation of the edge's triangles (polar angle of F) for cst.
//               The spring does not see the strain across itself: taken as 0 (docs/model.md §6
//               leaves the measure open; docs/fracture.md).
// Compression never breaks a spring: with either measure the chord must be stretched
// (eps_n > 0), and the measure must pass eps_t.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "lsma/core/vocabulary.hpp"
#include "lsma/fracture/break_event.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

// StrainMeasure and its names are in core/vocabulary.hpp.

/// The event of spring s breaking (its reference midpoint from the lattice).
BreakEvent make_break_event(const Lattice& lat, int s, double time, long step, double strain,
                            double threshold, BreakMode mode);

class BreakPass {
 public:
  /// critical_strain: per spring (fracture/strength.hpp; unbreakable where it never breaks).
  /// The mesh supplies the triangles of each edge (principal measure of cst).
  BreakPass(const Lattice& lat, const TriMesh& mesh, std::vector<double> critical_strain,
            StrainMeasure measure);

  /// Breaks the springs above their threshold at displacements (u, v, phi) and appends
  /// one event per broken spring to `log`, in increasing spring id. Returns their number.
  int run(Lattice& lat, const double* u, const double* v, const double* phi, double time, long step,
          std::vector<BreakEvent>& log);

  /// The measure of spring s (either measure, whatever the pass uses).
  double strain(const Lattice& lat, int s, const double* u, const double* v, const double* phi,
                StrainMeasure measure) const;
  StrainMeasure measure() const { return measure_; }
  const std::vector<double>& critical_strain() const { return critical_; }
  /// Springs that can break, in increasing id.
  const std::vector<int>& breakable() const { return breakable_; }

 private:
  double triangle_rotation(int e, const Lattice& lat, const double* u, const double* v) const;
  StrainMeasure measure_;
  std::vector<double> critical_;
  std::vector<int> breakable_;
  // Per breakable spring, a squared chord length below which the normal strain is surely
  // under the threshold: (L0 (1 + max(eps_t, 0)))^2 (1 - 1e-9). The margin dwarfs the round-off of
  // the strain, so this filter changes no decision; it only skips the square root and the
  // division for the springs far from breaking (nearly all, every step).
  std::vector<double> surely_intact_length2_;
  std::vector<std::uint8_t> over_;   // per breakable spring, scratch of run()
  std::vector<double> over_strain_;  // its strain, scratch of run()
  bool rotation_dof_ = true;
  // cst principal measure: up to two triangles per spring, their corners and the inverse of
  // the reference edge matrix [X1 - X0, X2 - X0] (row-major).
  std::vector<std::array<int, 2>> spring_tris_;
  std::vector<std::array<int, 3>> tri_;
  std::vector<std::array<double, 4>> tri_inverse_;
};

}  // namespace lsma
