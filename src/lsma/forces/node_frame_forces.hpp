// Objective (rotation-invariant) spring forces for large rotations: the node-frame measure
// (docs/model.md §8). Each end of a spring measures the relative displacement in its own frame,
// turned by that node's rotation phi:
//   at node i:  D_i = [ R(phi_i)^T (x_j - x_i) - (X_j - X_i) ;  phi_j - phi_i ]
//   f_i = Rhat(phi_i) S D_i,          Rhat = diag(R, 1) turns the force back to the global frame
//   at node j:  D_j = [ R(phi_j)^T (x_j - x_i) - (X_j - X_i) ;  phi_j - phi_i ]
//   f_j = -Rhat(phi_j) S^T D_j
// with x = X + (u, v) the current positions. Properties (tested):
//  - a rigid motion (any rotation theta with phi = theta, any translation) gives D = 0 in
//    every spring, intact or after breakage: no spurious force at any angle;
//  - the linear limit is the FE model's K d: it is the node-frame form of
//    forces/reference_forces.hpp, whose terms phi_a S_ab (Y_ab, -X_ab, 0) are what K's
//    rigid-rotation identity puts on the diagonal (they sum to zero at an intact node of
//    lsma or cst, not of opt).
//  - it derives from no potential: energy and angular momentum are conserved up to terms of
//    second order in the strain (docs/large_deformation.md).
// Two loops, each bit-identical for any thread count, agreeing with each other to round-off
// (docs/performance.md):
//  - spring sweep (AVX2 + FMA, springs sorted by i: the default where possible;
//    forces/node_frame_sweep.hpp): one pass over the springs for the frames, one for the forces,
//    each spring read once per pass, the rotation applied once per node;
//  - node loop (SSE2; other lattices, LSMA_KERNEL=sse2): each node turns its own frame and sums
//    its springs in CSR order, reading each spring from both ends.
// The chord frame's rotation is taken as (cos, sin) = (x, y) / r straight from its angle's
// arguments.
#pragma once

#include <vector>

#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_sweep.hpp"
#include "lsma/forces/reference_forces.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// Which rotation turns a node's frame. phi: its own rotation (docs/model.md §8's candidate).
/// chords: the best-fit rotation of the chords of the node's intact springs, the angle of
/// the polar decomposition of F_a = sum_b e_ab X_ab^T / L_ab^2, atan2(F21 - F12, F11 + F22).
/// Both are objective, and both give K d in the linear limit for lsma and cst (any scalar
/// frame angle per node does: its extra term omega_a sum_b S_ab (Y_ab, -X_ab, 0) vanishes
/// at intact nodes). For opt that sum does not vanish and must be phi_a sum_b S_ab (...):
/// with chord frames each end adds (phi_a - omega_a) (Y_ab, -X_ab) to its relative
/// displacement, which is objective too (phi and omega turn together) and zero for phi frames.
/// Allman's phi is a vertex rotation, not the material rotation, and its equal-rotation mode
/// is soft: turning frames by it couples that mode into the response of slender bodies
/// (docs/large_deformation.md); the chord frame leaves phi to the block S alone.
enum class NodeFrame { phi, chords };

class NodeFrameForceKernel {
 public:
  /// `instructions`: `best` runs the spring sweep where it applies, else the node loop;
  /// `avx2_node_loop` evaluates the sweep's per-node form at every node (the same bits as the
  /// sweep; for tests); `sse2` always runs the node loop.
  explicit NodeFrameForceKernel(NodeFrame frame = NodeFrame::phi,
                                KernelInstructions instructions = KernelInstructions::best)
      : frame_(frame), instructions_(instructions) {}
  /// Overwrites fu, fv, fphi (length n) with the internal forces at displacement (u, v, phi).
  void compute(const Lattice& lat, const double* u, const double* v, const double* phi, double* fu,
               double* fv, double* fphi);
  /// The same forces at the listed nodes only (the others untouched), with the bits compute()
  /// gives them: each node's force depends only on its own springs and frame. Serial.
  void compute_at(const Lattice& lat, const std::vector<int>& nodes, const double* u,
                  const double* v, const double* phi, double* fu, double* fv, double* fphi);

 private:
  bool sweep_applies(const Lattice& lat) const {
    return instructions_ != KernelInstructions::sse2 && detail::node_frame_sweep_applies(lat);
  }
  NodeFrame frame_;
  KernelInstructions instructions_;
  detail::NodeFrameSweepScratch sweep_;
};

/// The relative displacement D_i of spring s measured at its node i (translation part in
/// node i's frame) -- the strain measure of the node-frame construction (for output and
/// breaking): normal strain D.n0 / L0, with n0 the reference direction.
void node_frame_relative_displacement(const Lattice& lat, int s, const double* u, const double* v,
                                      const double* phi, double out[3]);

}  // namespace lsma

#include <cmath>
#include <complex>
#include <vector>

namespace lsma {

/// Reference implementation of the node-frame forces (serial, spring by spring, scatter),
/// generic in the scalar so that it can be differentiated exactly by the complex step:
/// with T = std::complex<double> and a perturbation i h of one DOF, Im(f) / h is the
/// derivative to round-off (no subtraction). Same formula as NodeFrameForceKernel, written
/// without the cos - 1 rewriting. Overwrites fu, fv, fphi (length n).
inline double frame_atan2(double y, double x) { return std::atan2(y, x); }
/// atan2 carried to first order in the imaginary parts (enough for the complex step).
inline std::complex<double> frame_atan2(std::complex<double> y, std::complex<double> x) {
  const double r2 = x.real() * x.real() + y.real() * y.real();
  return {std::atan2(y.real(), x.real()), (x.real() * y.imag() - y.real() * x.imag()) / r2};
}

/// phi - angle brought into [-pi, pi]: a frame angle from atan2 lives there while phi, a
/// total rotation, does not (the offsets of opt's chord frames and element frames).
inline double frame_offset(double phi, double angle) {
  return std::remainder(phi - angle, 2.0 * M_PI);
}
inline std::complex<double> frame_offset(std::complex<double> phi, std::complex<double> angle) {
  const std::complex<double> d = phi - angle;
  return d - 2.0 * M_PI * std::round(d.real() / (2.0 * M_PI));
}

/// A frame's rotation as (cos - 1, sin, cos). cos - 1 = -2 sin^2(angle / 2) keeps
/// R^T e - X = d + (cos - 1) e + ... free of the cancellation of the reference chord X against
/// the (small) relative displacement d.
struct FrameRotation {
  double cm1, sn, c;
};
inline FrameRotation rotation_of_angle(double angle) {
  const double h = std::sin(0.5 * angle);
  const double cm1 = -2.0 * h * h;
  return {cm1, std::sin(angle), 1.0 + cm1};
}
/// The rotation of angle atan2(y, x) straight from its arguments, without atan2 and sines:
/// cos = x / r, sin = y / r, and for x > 0 cos - 1 = (x - r) / r = -y^2 / (r (r + x)) without
/// cancellation (for x <= 0, x / r - 1 has none); one division gives both that and 1 / r.
inline FrameRotation rotation_of_arguments(double y, double x) {
  const double r = std::sqrt(x * x + y * y);
  if (!(r > 0)) return {0.0, 0.0, 1.0};  // atan2(0, 0) = 0
  const double q = x > 0 ? 1.0 / (r * (r + x)) : 0.0;
  const double inv = x > 0 ? (r + x) * q : 1.0 / r;  // 1 / r = (r + x) / (r (r + x))
  const double c = x * inv;
  return {x > 0 ? -(y * y) * q : c - 1.0, y * inv, c};
}

/// The arguments of node a's chord-frame angle (NodeFrame::chords), generic in the scalar:
/// y = F21 - F12 and x = F11 + F22, the angle atan2(y, x), and (x, y) / |(x, y)| its cosine and
/// sine. False (y, x untouched) when no chord weighs anything: the frame is then phi's.
template <class T>
bool chord_frame_arguments(const Lattice& lat, int a, const T* u, const T* v, T& y, T& x) {
  T f11(0.0), f12(0.0), f21(0.0), f22(0.0);
  double w = 0;
  const auto& adj = lat.adjacency;
  const double* weight =
      lat.springs.frame_weight.empty() ? nullptr : lat.springs.frame_weight.data();
  for (int k = adj.offset[a]; k < adj.offset[a + 1]; ++k) {
    const int s = adj.slot[k] / 2;
    if (lat.springs.state[s] != SpringState::intact) continue;
    const int b = lat.springs.i[s] == a ? lat.springs.j[s] : lat.springs.i[s];
    const double X = lat.nodes.x0[b] - lat.nodes.x0[a], Y = lat.nodes.y0[b] - lat.nodes.y0[a];
    if (weight) {  // a softening lattice: each chord weighs what its spring has left
      const double inv = weight[s] / (X * X + Y * Y);
      const T dx = u[b] - u[a], dy = v[b] - v[a];
      f11 += dx * (X * inv);
      f12 += dx * (Y * inv);
      f21 += dy * (X * inv);
      f22 += dy * (Y * inv);
      w += weight[s];
      continue;
    }
    const double inv = 1.0 / (X * X + Y * Y);
    const T dx = u[b] - u[a], dy = v[b] - v[a];
    f11 += dx * (X * inv);
    f12 += dx * (Y * inv);
    f21 += dy * (X * inv);
    f22 += dy * (Y * inv);
    w += 1.0;
  }
  if (!(w > 0)) return false;
  // sum X X^T / L^2 is symmetric with trace w: it adds only w to F11 + F22.
  y = f21 - f12;
  x = w + f11 + f22;
  return true;
}

/// The frame angle of node a (NodeFrame::chords), generic in the scalar.
template <class T>
T chord_frame_angle(const Lattice& lat, int a, const T* u, const T* v, T fallback) {
  T y, x;
  return chord_frame_arguments(lat, a, u, v, y, x) ? frame_atan2(y, x) : fallback;
}

template <class T>
void node_frame_forces_generic(const Lattice& lat, const T* u, const T* v, const T* phi, T* fu,
                               T* fv, T* fphi, NodeFrame frame = NodeFrame::phi) {
  using std::cos;
  using std::sin;
  const int n = lat.n_nodes();
  for (int a = 0; a < n; ++a) fu[a] = fv[a] = fphi[a] = T(0.0);
  const auto& nd = lat.nodes;
  std::vector<T> angle(phi, phi + n);
  const bool offsets = frame == NodeFrame::chords && lat.node_frame_forces;
  if (frame == NodeFrame::chords)
    for (int a = 0; a < n; ++a) angle[a] = chord_frame_angle(lat, a, u, v, phi[a]);
  for (int s = 0; s < lat.n_springs(); ++s) {
    if (lat.springs.state[s] != SpringState::intact) continue;
    const int i = lat.springs.i[s], j = lat.springs.j[s];
    const double* S = &lat.springs.block[9 * static_cast<std::size_t>(s)];
    const double X = nd.x0[j] - nd.x0[i], Y = nd.y0[j] - nd.y0[i];
    const T ex = X + u[j] - u[i], ey = Y + v[j] - v[i], dphi = phi[j] - phi[i];
    for (int end = 0; end < 2; ++end) {
      const int a = end == 0 ? i : j;
      const T c = cos(angle[a]), sn = sin(angle[a]);
      T d0 = c * ex + sn * ey - X, d1 = -sn * ex + c * ey - Y;
      if (offsets) {
        const T o = frame_offset(phi[a], angle[a]);
        d0 += o * Y;
        d1 -= o * X;
      }
      T g0, g1, g2;
      if (end == 0) {
        g0 = S[0] * d0 + S[1] * d1 + S[2] * dphi;
        g1 = S[3] * d0 + S[4] * d1 + S[5] * dphi;
        g2 = S[6] * d0 + S[7] * d1 + S[8] * dphi;
      } else {
        g0 = -(S[0] * d0 + S[3] * d1 + S[6] * dphi);
        g1 = -(S[1] * d0 + S[4] * d1 + S[7] * dphi);
        g2 = -(S[2] * d0 + S[5] * d1 + S[8] * dphi);
      }
      fu[a] += c * g0 - sn * g1;
      fv[a] += sn * g0 + c * g1;
      fphi[a] += g2;
    }
  }
}

}  // namespace lsma
