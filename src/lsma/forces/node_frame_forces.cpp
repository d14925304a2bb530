#include "lsma/forces/node_frame_forces.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lsma {

void node_frame_relative_displacement(const Lattice& lat, int s, const double* u, const double* v,
                                      const double* phi, double out[3]) {
  const int i = lat.springs.i[s], j = lat.springs.j[s];
  const auto& nd = lat.nodes;
  const double X = nd.x0[j] - nd.x0[i], Y = nd.y0[j] - nd.y0[i];
  const double dx = u[j] - u[i], dy = v[j] - v[i];
  const double ex = X + dx, ey = Y + dy;
  const double h = std::sin(0.5 * phi[i]);
  const double cm1 = -2.0 * h * h, sn = std::sin(phi[i]);
  out[0] = dx + cm1 * ex + sn * ey;
  out[1] = dy + cm1 * ey - sn * ex;
  out[2] = phi[j] - phi[i];
}

namespace {

using Arrays = detail::NodeFrameArrays;

// chord_frame_arguments (node_frame_forces.hpp) for doubles, in the kernel's arrays: the same
// operations in the same order (an unweighted chord weighs 1.0), inlined into the node's
// force.
inline bool chord_arguments(const Arrays& A, int a, double& y, double& x) {
  const double* __restrict u = A.u;
  const double* __restrict v = A.v;
  const double* __restrict x0 = A.x0;
  const double* __restrict y0 = A.y0;
  const int* __restrict si = A.si;
  const int* __restrict sj = A.sj;
  const SpringState* __restrict state = A.state;
  const int* __restrict slot = A.slot;
  const double* __restrict weight = A.weight;
  double f11 = 0.0, f12 = 0.0, f21 = 0.0, f22 = 0.0, w = 0.0;
  for (int k = A.offset[a]; k < A.offset[a + 1]; ++k) {
    const int s = slot[k] >> 1;
    if (state[s] != SpringState::intact) continue;
    const int b = si[s] == a ? sj[s] : si[s];
    const double X = x0[b] - x0[a], Y = y0[b] - y0[a];
    const double ws = weight ? weight[s] : 1.0;
    const double inv = ws / (X * X + Y * Y);
    const double dx = u[b] - u[a], dy = v[b] - v[a];
    f11 += dx * (X * inv);
    f12 += dx * (Y * inv);
    f21 += dy * (X * inv);
    f22 += dy * (Y * inv);
    w += ws;
  }
  if (!(w > 0)) return false;
  y = f21 - f12;
  x = w + f11 + f22;
  return true;
}

// The force at node a: its frame's rotation as (cos - 1, sin), then its springs in CSR order.
// Each node needs only its own frame, so any set of nodes can be evaluated on its own with the
// same bits as the whole pass.
inline void node_force(const Arrays& A, int a, double& fx, double& fy, double& fz) {
  const double* __restrict u = A.u;
  const double* __restrict v = A.v;
  const double* __restrict phi = A.phi;
  const double* __restrict x0 = A.x0;
  const double* __restrict y0 = A.y0;
  const int* __restrict si = A.si;
  const int* __restrict sj = A.sj;
  const double* __restrict block = A.block;
  const SpringState* __restrict state = A.state;
  const int* __restrict offset = A.offset;
  const int* __restrict slot = A.slot;
  const bool offsets = A.offsets;
  // cos - 1 = -2 sin^2(angle/2) (and its equivalents below): with it, R^T e - X = d + (c - 1) e
  // + ... has no cancellation of the reference vector X against the (small) relative
  // displacement d.
  double cm1, sn, c, offset_a = 0.0;
  double fy_arg = 0, fx_arg = 0;
  if (A.chords && chord_arguments(A, a, fy_arg, fx_arg)) {
    const FrameRotation R = rotation_of_arguments(fy_arg, fx_arg);
    cm1 = R.cm1;
    sn = R.sn;
    c = R.c;
    if (offsets) offset_a = frame_offset(phi[a], std::atan2(fy_arg, fx_arg));
  } else {
    const double angle = phi[a];
    const FrameRotation R = rotation_of_angle(angle);
    cm1 = R.cm1;
    sn = R.sn;
    c = R.c;
    if (offsets) offset_a = frame_offset(phi[a], angle);
  }
#if defined(__SSE2__)
  // (x, y) pairs in one SSE2 register; each lane does the scalar code's operations in its
  // order (a - b as a + (-b), which is exact), so both paths give the same bits in the
  // baseline x86-64 build. (With -mfma or -march=native GCC contracts a*b + c into fused
  // multiply-adds, here and in the scalar code alike: other bits, still thread-independent.)
  const __m128d c_sn = _mm_set_pd(sn, c), msn_c = _mm_set_pd(c, -sn);
  const __m128d cm1v = _mm_set1_pd(cm1), snv = _mm_set1_pd(sn), offv = _mm_set1_pd(offset_a);
  const __m128d flip = _mm_set_pd(-0.0, 0.0);  // negates lane 1
  __m128d xy = _mm_setzero_pd();
  double z = 0.0;
  for (int k = offset[a]; k < offset[a + 1]; ++k) {
    const int sl = slot[k];
    const int s = sl >> 1;
    if (state[s] != SpringState::intact) {  // adds +0.0, as the former buffer's zeros did
      xy = _mm_add_pd(xy, _mm_setzero_pd());
      z += 0.0;
      continue;
    }
    const int i = si[s], j = sj[s];
    const double* S = block + 9 * static_cast<std::size_t>(s);
    const __m128d dxy = _mm_sub_pd(_mm_set_pd(v[j], u[j]), _mm_set_pd(v[i], u[i]));
    const __m128d XY = _mm_sub_pd(_mm_set_pd(y0[j], x0[j]), _mm_set_pd(y0[i], x0[i]));
    const __m128d exy = _mm_add_pd(XY, dxy);
    const double dphi = phi[j] - phi[i];
    // (Y, -X) (phi - angle) for opt's chord frames, else zeros
    const __m128d o =
        offsets ? _mm_mul_pd(_mm_xor_pd(_mm_shuffle_pd(XY, XY, 1), flip), offv) : _mm_setzero_pd();
    // d = d + (cm1 e) + sn (ey, -ex) + o, the relative displacement in this node's frame
    __m128d d = _mm_add_pd(dxy, _mm_mul_pd(cm1v, exy));
    d = _mm_add_pd(d, _mm_mul_pd(snv, _mm_xor_pd(_mm_shuffle_pd(exy, exy, 1), flip)));
    d = _mm_add_pd(d, o);
    const __m128d d0 = _mm_unpacklo_pd(d, d), d1 = _mm_unpackhi_pd(d, d), dp = _mm_set1_pd(dphi);
    const double d0s = _mm_cvtsd_f64(d), d1s = _mm_cvtsd_f64(d1);
    if (sl & 1) {  // a is node j: f_j = -Rhat S^T D_j
      const __m128d hj = _mm_add_pd(
          _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(S), d0), _mm_mul_pd(_mm_loadu_pd(S + 3), d1)),
          _mm_mul_pd(_mm_loadu_pd(S + 6), dp));
      const __m128d r = _mm_add_pd(_mm_mul_pd(c_sn, _mm_unpacklo_pd(hj, hj)),
                                   _mm_mul_pd(msn_c, _mm_unpackhi_pd(hj, hj)));
      xy = _mm_sub_pd(xy, r);
      z += -(S[2] * d0s + S[5] * d1s + S[8] * dphi);
    } else {  // a is node i: f_i = Rhat S D_i
      const __m128d s03 = _mm_set_pd(S[3], S[0]), s14 = _mm_set_pd(S[4], S[1]),
                    s25 = _mm_set_pd(S[5], S[2]);
      const __m128d g =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(s03, d0), _mm_mul_pd(s14, d1)), _mm_mul_pd(s25, dp));
      xy = _mm_add_pd(xy, _mm_add_pd(_mm_mul_pd(c_sn, _mm_unpacklo_pd(g, g)),
                                     _mm_mul_pd(msn_c, _mm_unpackhi_pd(g, g))));
      z += S[6] * d0s + S[7] * d1s + S[8] * dphi;
    }
  }
  const double x = _mm_cvtsd_f64(xy), y = _mm_cvtsd_f64(_mm_unpackhi_pd(xy, xy));
#else
  double x = 0.0, y = 0.0, z = 0.0;
  for (int k = offset[a]; k < offset[a + 1]; ++k) {
    const int sl = slot[k];
    const int s = sl >> 1;
    if (state[s] != SpringState::intact) {  // adds +0.0, as the buffer's zeros did
      x += 0.0;
      y += 0.0;
      z += 0.0;
      continue;
    }
    const int i = si[s], j = sj[s];
    const double* S = block + 9 * static_cast<std::size_t>(s);
    const double dx = u[j] - u[i], dy = v[j] - v[i];
    const double ex = x0[j] - x0[i] + dx, ey = y0[j] - y0[i] + dy;
    const double dphi = phi[j] - phi[i];
    double o0 = 0.0, o1 = 0.0;  // the offset's terms, (Y, -X) (phi - angle)
    if (offsets) {
      const double X = x0[j] - x0[i], Y = y0[j] - y0[i];
      o0 = Y * offset_a;
      o1 = -X * offset_a;
    }
    // the relative displacement in this node's frame
    const double d0 = dx + cm1 * ex + sn * ey + o0, d1 = dy + cm1 * ey - sn * ex + o1;
    if (sl & 1) {  // a is node j: f_j = -Rhat S^T D_j
      const double h0 = S[0] * d0 + S[3] * d1 + S[6] * dphi;
      const double h1 = S[1] * d0 + S[4] * d1 + S[7] * dphi;
      x += -(c * h0 - sn * h1);
      y += -(sn * h0 + c * h1);
      z += -(S[2] * d0 + S[5] * d1 + S[8] * dphi);
    } else {  // a is node i: f_i = Rhat S D_i
      const double g0 = S[0] * d0 + S[1] * d1 + S[2] * dphi;
      const double g1 = S[3] * d0 + S[4] * d1 + S[5] * dphi;
      x += c * g0 - sn * g1;
      y += sn * g0 + c * g1;
      z += S[6] * d0 + S[7] * d1 + S[8] * dphi;
    }
  }
#endif
  fx = x;
  fy = y;
  fz = z;
}

}  // namespace

// The node loop: one pass over the nodes, as SpringForceKernel's: race-free, each node on its own,
// the same bits for any thread count.
void NodeFrameForceKernel::compute(const Lattice& lat, const double* u, const double* v,
                                   const double* phi, double* __restrict fu, double* __restrict fv,
                                   double* __restrict fphi) {
  const int n = lat.n_nodes();
  if (sweep_applies(lat)) {
    if (instructions_ == KernelInstructions::best) {
      detail::node_frame_sweep(lat, frame_, u, v, phi, fu, fv, fphi, sweep_);
    } else {  // the sweep's per-node form at every node
#pragma omp parallel for schedule(static)
      for (int a = 0; a < n; ++a)
        detail::node_frame_force_at(lat, frame_, &a, 1, u, v, phi, fu, fv, fphi);
    }
    return;
  }
  const Arrays A = detail::node_frame_arrays(lat, frame_, u, v, phi);
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) node_force(A, a, fu[a], fv[a], fphi[a]);
}

void NodeFrameForceKernel::compute_at(const Lattice& lat, const std::vector<int>& nodes,
                                      const double* u, const double* v, const double* phi,
                                      double* fu, double* fv, double* fphi) {
  if (sweep_applies(lat)) {
    detail::node_frame_force_at(lat, frame_, nodes.data(), nodes.size(), u, v, phi, fu, fv, fphi);
    return;
  }
  const Arrays A = detail::node_frame_arrays(lat, frame_, u, v, phi);
  for (int a : nodes) node_force(A, a, fu[a], fv[a], fphi[a]);
}

}  // namespace lsma
