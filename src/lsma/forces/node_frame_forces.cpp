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

// One pass over the nodes, as SpringForceKernel: each node needs only its own frame, so it
// turns its own angle into (cos - 1, sin) and sums its springs in CSR order. Same operations
// in the same order as the former two-pass form with a slot buffer: the same bits, without
// the 48 bytes per spring written and read back every step.
void NodeFrameForceKernel::compute(const Lattice& lat, const double* __restrict u,
                                   const double* __restrict v, const double* __restrict phi,
                                   double* __restrict fu, double* __restrict fv,
                                   double* __restrict fphi) {
  const int n = lat.n_nodes();
  const double* __restrict x0 = lat.nodes.x0.data();
  const double* __restrict y0 = lat.nodes.y0.data();
  const int* __restrict si = lat.springs.i.data();
  const int* __restrict sj = lat.springs.j.data();
  const double* __restrict block = lat.springs.block.data();
  const SpringState* __restrict state = lat.springs.state.data();
  const int* __restrict offset = lat.adjacency.offset.data();
  const int* __restrict slot = lat.adjacency.slot.data();
  const NodeFrame frame = frame_;
  // opt with chord frames: the offset phi - angle per node (node_frame_forces.hpp).
  const bool offsets = frame == NodeFrame::chords && lat.node_frame_forces;

#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) {
    const double angle =
        frame == NodeFrame::chords ? chord_frame_angle(lat, a, u, v, phi[a]) : phi[a];
    // cos - 1 = -2 sin^2(angle/2): with it, R^T e - X = d + (c - 1) e + ... has no
    // cancellation of the reference vector X against the (small) relative displacement d.
    const double h = std::sin(0.5 * angle);
    const double cm1 = -2.0 * h * h, sn = std::sin(angle), c = 1.0 + cm1;
    const double offset_a = offsets ? frame_offset(phi[a], angle) : 0.0;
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
      const __m128d o = offsets ? _mm_mul_pd(_mm_xor_pd(_mm_shuffle_pd(XY, XY, 1), flip), offv)
                                : _mm_setzero_pd();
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
    fu[a] = x;
    fv[a] = y;
    fphi[a] = z;
  }
}

}  // namespace lsma
