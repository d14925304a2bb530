// Objective (rotation-invariant) spring forces for large rotations: the node-frame measure
// (spec §8). Each end of a spring measures the relative displacement in its own frame,
// turned by that node's rotation phi:
//   at node i:  D_i = [ R(phi_i)^T (x_j - x_i) - (X_j - X_i) ;  phi_j - phi_i ]
//   f_i = Rhat(phi_i) S D_i,          Rhat = diag(R, 1) turns the force back to the global frame
//   at node j:  D_j = [ R(phi_j)^T (x_j - x_i) - (X_j - X_i) ;  phi_j - phi_i ]
//   f_j = -Rhat(phi_j) S^T D_j
// with x = X + (u, v) the current positions. Properties (tested):
//  - a rigid motion (any rotation theta with phi = theta, any translation) gives D = 0 in
//    every spring, intact or after breakage: no spurious force at any angle;
//  - the linear limit is the FE model's K d: the extra terms phi_a S_ab (Y_ab, -X_ab, 0)
//    sum to zero over an intact node's springs, because K annihilates a rigid rotation
//    about a (spec §4); this also holds for elements whose uniform-phi mode carries energy.
//  - it derives from no potential: energy and angular momentum are conserved up to terms of
//    second order in the strain (docs/large_deformation.md).
// Same two-pass, slot-buffer structure as SpringForceKernel: race-free and bit-identical for
// any thread count. The per-node cos/sin are computed once per call.
#pragma once

#include <vector>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

class NodeFrameForceKernel {
 public:
  /// Overwrites fu, fv, fphi (length n) with the internal forces at displacement (u, v, phi).
  void compute(const Lattice& lat, const double* u, const double* v, const double* phi, double* fu,
               double* fv, double* fphi);

 private:
  std::vector<double> slots_;  // 3 per slot (2 s + side), length 6m
  std::vector<double> cs_;     // cos(phi) - 1 and sin(phi) per node, length 2n
};

/// The relative displacement D_i of spring s measured at its node i (translation part in
/// node i's frame) -- the strain measure of the node-frame construction (for output and
/// breaking): normal strain D.n0 / L0, with n0 the reference direction.
void node_frame_relative_displacement(const Lattice& lat, int s, const double* u, const double* v,
                                      const double* phi, double out[3]);

}  // namespace lsma
