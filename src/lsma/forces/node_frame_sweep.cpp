#include "lsma/forces/node_frame_sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "lsma/forces/avx2_block_sums.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/forces/node_frame_forces.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define LSMA_NODE_FRAME_SWEEP 1
#endif

namespace lsma::detail {

bool node_frame_sweep_applies(const Lattice& lat) {
#if defined(LSMA_NODE_FRAME_SWEEP)
  return SpringForceKernel::avx2_available() && !lat.adjacency.first_as_i.empty() &&
         lat.adjacency.max_span < SpringForceKernel::max_sweep_span;
#else
  (void)lat;
  return false;
#endif
}

NodeFrameArrays node_frame_arrays(const Lattice& lat, NodeFrame frame, const double* u,
                                  const double* v, const double* phi) {
  return {u,
          v,
          phi,
          lat.nodes.x0.data(),
          lat.nodes.y0.data(),
          lat.springs.i.data(),
          lat.springs.j.data(),
          lat.springs.block.data(),
          lat.springs.state.data(),
          lat.adjacency.offset.data(),
          lat.adjacency.slot.data(),
          lat.adjacency.first_as_i.empty() ? nullptr : lat.adjacency.first_as_i.data(),
          lat.springs.frame_weight.empty() ? nullptr : lat.springs.frame_weight.data(),
          frame == NodeFrame::chords,
          frame == NodeFrame::chords && lat.node_frame_forces};
}

#if defined(LSMA_NODE_FRAME_SWEEP)
namespace {

using SweepArrays = NodeFrameArrays;

// Spring s's term of the chord sums (i < j; the same term at both ends), lanes
// (w + w (dx X + dy Y) / L^2,  w (dy X - dx Y) / L^2,  w,  0), w the chord's weight.
// Scalar code: with -ffp-contract=off (CMakeLists.txt) nothing here is fused.
__attribute__((target("avx2,fma"))) inline __m256d chord_term(const SweepArrays& A, int s, int i,
                                                              int j) {
  const double X = A.x0[j] - A.x0[i], Y = A.y0[j] - A.y0[i];
  const double w = A.weight ? A.weight[s] : 1.0;
  const double inv = w / (X * X + Y * Y);
  const double dx = A.u[j] - A.u[i], dy = A.v[j] - A.v[i];
  return _mm256_set_pd(0.0, w, (dy * X - dx * Y) * inv, w + (dx * X + dy * Y) * inv);
}

// Node a's frame (cos - 1, sin, cos, offset) into F, from its chord sums (x, y, w, -): the
// rotation straight from the arguments of its angle atan2(y, x), as the node loop takes it
// (node_frame_forces.cpp): cos = x / r, sin = y / r, and for x > 0 cos - 1 = -y^2 / (r (r + x))
// without cancellation. No chord with weight: phi's frame.
__attribute__((target("avx2,fma"))) inline void store_frame(const SweepArrays& A, int a,
                                                            __m256d sums, double* __restrict F) {
  alignas(32) double q[4];
  _mm256_store_pd(q, sums);
  const double x = q[0], y = q[1], w = q[2];
  FrameRotation R;
  double offset = 0.0;
  if (A.chords && w > 0) {
    R = rotation_of_arguments(y, x);
    if (A.offsets) offset = frame_offset(A.phi[a], std::atan2(y, x));
  } else {
    R = rotation_of_angle(A.phi[a]);
  }
  F[0] = R.cm1;
  F[1] = R.sn;
  F[2] = R.c;
  F[3] = offset;
}

// Spring (i, j) as both ends see it before their frames turn it.
struct SpringMotion {
  __m128d d;       // (u_j - u_i, v_j - v_i)
  __m128d e_perp;  // (e_y, -e_x) of the current chord e = X + d
  __m128d e;
  __m128d X_perp;  // (Y, -X) of the reference chord
  double dphi;
};

__attribute__((target("avx2,fma"))) inline SpringMotion spring_motion(const SweepArrays& A, int i,
                                                                      int j) {
  const __m128d flip = _mm_set_pd(-0.0, 0.0);  // negates lane 1
  SpringMotion m;
  m.d = _mm_sub_pd(_mm_set_pd(A.v[j], A.u[j]), _mm_set_pd(A.v[i], A.u[i]));
  const __m128d X = _mm_sub_pd(_mm_set_pd(A.y0[j], A.x0[j]), _mm_set_pd(A.y0[i], A.x0[i]));
  m.e = _mm_add_pd(X, m.d);
  m.e_perp = _mm_xor_pd(_mm_shuffle_pd(m.e, m.e, 1), flip);
  m.X_perp = _mm_xor_pd(_mm_shuffle_pd(X, X, 1), flip);
  m.dphi = A.phi[j] - A.phi[i];
  return m;
}

// The spring's relative displacement in the frame F of one of its ends, lanes (D0, D1, dphi, 0):
//   D = d + (cos - 1) e + sin (e_y, -e_x) + offset (Y, -X)  (= R^T e - X + offset (Y, -X)).
__attribute__((target("avx2,fma"))) inline __m256d framed(const SpringMotion& m,
                                                          const double* __restrict F,
                                                          bool offsets) {
  __m128d D = _mm_add_pd(m.d, _mm_mul_pd(_mm_set1_pd(F[0]), m.e));
  D = _mm_add_pd(D, _mm_mul_pd(_mm_set1_pd(F[1]), m.e_perp));
  if (offsets) D = _mm_add_pd(D, _mm_mul_pd(_mm_set1_pd(F[3]), m.X_perp));
  return _mm256_set_m128d(_mm_set_sd(m.dphi), D);
}

// S^T D as sum_r D_r (row r of S), rows s0, s1, s2 (its fourth lane is not used).
__attribute__((target("avx2,fma"))) inline __m256d transposed_product(__m256d s0, __m256d s1,
                                                                      __m256d s2, __m256d D) {
  const __m256d D0 = _mm256_permute4x64_pd(D, 0x00), D1 = _mm256_permute4x64_pd(D, 0x55),
                D2 = _mm256_permute4x64_pd(D, 0xAA);
  __m256d t = _mm256_mul_pd(s0, D0);
  t = _mm256_fmadd_pd(s1, D1, t);
  return _mm256_fmadd_pd(s2, D2, t);
}

// Node a's force: its i-side row sums r0, r1, r2 (of S D) and its j-side sum fj (of -S^T D)
// combined (detail::node_sum) and turned by its frame F: f = Rhat (sum S D - sum S^T D).
__attribute__((target("avx2,fma"))) inline void store_force(__m256d r0, __m256d r1, __m256d r2,
                                                            __m256d fj, const double* F,
                                                            double* __restrict fu,
                                                            double* __restrict fv,
                                                            double* __restrict fphi, int a) {
  const NodeSum f = node_sum(r0, r1, r2, fj);
  const double x = _mm_cvtsd_f64(f.xy), y = _mm_cvtsd_f64(_mm_unpackhi_pd(f.xy, f.xy));
  const double sn = F[1], c = F[2];
  fu[a] = c * x - sn * y;
  fv[a] = sn * x + c * y;
  fphi[a] = f.z;
}

__attribute__((target("avx2,fma"))) inline void add_to(double* __restrict entry, __m256d t) {
  _mm256_storeu_pd(entry, _mm256_add_pd(_mm256_loadu_pd(entry), t));
}
__attribute__((target("avx2,fma"))) inline void subtract_from(double* __restrict entry, __m256d t) {
  _mm256_storeu_pd(entry, _mm256_sub_pd(_mm256_loadu_pd(entry), t));
}

inline double* ring_entry(double* ring, int a, int mask) { return ring + 4 * (a & mask); }

// Node a's frame into its entry of the frame ring: its springs as node i add their chord terms
// to its sums and park them for their nodes j (below frames_end); its terms as node j are
// waiting in its entry of the chord ring.
__attribute__((target("avx2,fma"))) inline void frame_step(const SweepArrays& A, int a,
                                                           int frames_end, double* chords,
                                                           double* frames, int mask) {
  const __m256d zero = _mm256_setzero_pd();
  if (!A.chords) {
    store_frame(A, a, zero, ring_entry(frames, a, mask));
    return;
  }
  __m256d sums = zero;
  for (int s = A.first[a]; s < A.first[a + 1]; ++s) {
    if (A.state[s] != SpringState::intact) continue;
    const int b = A.sj[s];
    const __m256d q = chord_term(A, s, a, b);
    sums = _mm256_add_pd(sums, q);
    if (b < frames_end) add_to(ring_entry(chords, b, mask), q);
  }
  double* own = ring_entry(chords, a, mask);
  sums = _mm256_add_pd(sums, _mm256_loadu_pd(own));
  _mm256_storeu_pd(own, zero);  // free for node a + ring_size
  store_frame(A, a, sums, ring_entry(frames, a, mask));
}

// One sweep over the nodes in order, the frames running `span` nodes ahead of the forces: the
// forces of node a's springs need the frames of nodes up to a + span, and node a''s frame is
// complete once a' itself is reached (its springs as node j come from lower nodes). So both
// passes read the same window of nodes and springs while it is in cache, and the frames live
// in a ring of their own instead of an array of the whole lattice.
// Thread t owns nodes [begin, end) and writes only their forces. It computes the frames of
// [begin, min(n, end + span)), including `span` nodes of the next thread (the same bits: a
// frame is a function of its node alone), and the springs of the `span` nodes before `begin`
// that reach into its range again (their j-side terms only), so every node's sums have the
// order they have on one thread.
__attribute__((target("avx2,fma"))) void sweep(const SweepArrays& A, int span, int n, double* rings,
                                               int ring_size, double* __restrict fu,
                                               double* __restrict fv, double* __restrict fphi) {
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    const int begin = static_cast<int>(static_cast<long long>(n) * t / threads);
    const int end = static_cast<int>(static_cast<long long>(n) * (t + 1) / threads);
    const int pre = std::max(0, begin - span);
    const int frames_end =
        static_cast<int>(std::min<long long>(n, static_cast<long long>(end) + span));
    const std::size_t ring_doubles = 4 * static_cast<std::size_t>(ring_size);
    double* __restrict chords = rings + 3 * ring_doubles * t;  // j-side chord sums, per node
    double* __restrict frames = chords + ring_doubles;         // (cos - 1, sin, cos, offset)
    double* __restrict forces = frames + ring_doubles;         // j-side force sums, per node
    const int mask = ring_size - 1;
    const __m256d zero = _mm256_setzero_pd();
    const int* __restrict first = A.first;
    auto entry = [mask](double* ring, int a) { return ring_entry(ring, a, mask); };

    if (A.chords)
      for (int a = pre; a < begin; ++a)
        for (int s = first[a]; s < first[a + 1]; ++s) {
          const int b = A.sj[s];
          if (b < begin || b >= frames_end || A.state[s] != SpringState::intact) continue;
          add_to(entry(chords, b), chord_term(A, s, a, b));
        }
    int next_frame = begin;  // the frames of [begin, next_frame) are in the frame ring
    // node a's forces need the frames of a .. a + span
    for (; next_frame <= begin + span && next_frame < frames_end; ++next_frame)
      frame_step(A, next_frame, frames_end, chords, frames, mask);
    for (int a = pre; a < begin; ++a)
      for (int s = first[a]; s < first[a + 1]; ++s) {
        const int b = A.sj[s];
        if (b < begin || b >= end || A.state[s] != SpringState::intact) continue;
        const BlockRows S = block_rows(A.block + 9 * static_cast<std::size_t>(s));
        const __m256d Dj = framed(spring_motion(A, a, b), entry(frames, b), A.offsets);
        subtract_from(entry(forces, b), transposed_product(S.s0, S.s1, S.s2, Dj));
      }
    for (int a = begin; a < end; ++a) {
      if (next_frame <= a + span && next_frame < frames_end)
        frame_step(A, next_frame++, frames_end, chords, frames, mask);
      const double* __restrict Fa = entry(frames, a);
      __m256d r0 = zero, r1 = zero, r2 = zero;
      for (int s = first[a]; s < first[a + 1]; ++s) {
        if (A.state[s] != SpringState::intact) continue;
        const int b = A.sj[s];
        const BlockRows S = block_rows(A.block + 9 * static_cast<std::size_t>(s));
        const SpringMotion m = spring_motion(A, a, b);
        const __m256d Di = framed(m, Fa, A.offsets);
        r0 = _mm256_fmadd_pd(S.s0, Di, r0);
        r1 = _mm256_fmadd_pd(S.s1, Di, r1);
        r2 = _mm256_fmadd_pd(S.s2, Di, r2);
        if (b < end) {
          const __m256d Dj = framed(m, entry(frames, b), A.offsets);
          subtract_from(entry(forces, b), transposed_product(S.s0, S.s1, S.s2, Dj));
        }
      }
      double* own = entry(forces, a);
      const __m256d fj = _mm256_loadu_pd(own);
      _mm256_storeu_pd(own, zero);
      store_force(r0, r1, r2, fj, Fa, fu, fv, fphi, a);
    }
  }
}

// Node a alone, with the sweep's sums in the sweep's order: in CSR order a's springs as node
// j (lower ids: the springs are sorted by i) come before its springs as node i, and each
// group is in increasing id, as the ring and the registers receive them.
__attribute__((target("avx2,fma"))) void node_force(const SweepArrays& A, int a,
                                                    double* __restrict fu, double* __restrict fv,
                                                    double* __restrict fphi) {
  const __m256d zero = _mm256_setzero_pd();
  alignas(32) double F[4];
  if (A.chords) {
    __m256d as_i = zero, as_j = zero;
    for (int k = A.offset[a]; k < A.offset[a + 1]; ++k) {
      const int s = A.slot[k] >> 1;
      if (A.state[s] != SpringState::intact) continue;
      const __m256d q = chord_term(A, s, A.si[s], A.sj[s]);
      if (A.slot[k] & 1)
        as_j = _mm256_add_pd(as_j, q);
      else
        as_i = _mm256_add_pd(as_i, q);
    }
    store_frame(A, a, _mm256_add_pd(as_i, as_j), F);
  } else {
    store_frame(A, a, zero, F);
  }
  __m256d r0 = zero, r1 = zero, r2 = zero, fj = zero;
  for (int k = A.offset[a]; k < A.offset[a + 1]; ++k) {
    const int s = A.slot[k] >> 1;
    if (A.state[s] != SpringState::intact) continue;
    const BlockRows S = block_rows(A.block + 9 * static_cast<std::size_t>(s));
    const __m256d D = framed(spring_motion(A, A.si[s], A.sj[s]), F, A.offsets);
    if (A.slot[k] & 1) {
      fj = _mm256_sub_pd(fj, transposed_product(S.s0, S.s1, S.s2, D));
    } else {
      r0 = _mm256_fmadd_pd(S.s0, D, r0);
      r1 = _mm256_fmadd_pd(S.s1, D, r1);
      r2 = _mm256_fmadd_pd(S.s2, D, r2);
    }
  }
  store_force(r0, r1, r2, fj, F, fu, fv, fphi, a);
}

}  // namespace

void node_frame_sweep(const Lattice& lat, NodeFrame frame, const double* u, const double* v,
                      const double* phi, double* fu, double* fv, double* fphi,
                      NodeFrameSweepScratch& scratch) {
  const int span = lat.adjacency.max_span;
  int ring_size = 1;
  while (ring_size <= span) ring_size *= 2;
  // three rings per thread: chord sums, frames, force sums
  const std::size_t ring_doubles =
      3 * 4 * static_cast<std::size_t>(ring_size) * omp_get_max_threads();
  if (ring_size != scratch.ring_size || scratch.rings.size() < ring_doubles) {
    scratch.ring_size = ring_size;
    scratch.rings.assign(ring_doubles, 0.0);
  }
  sweep(node_frame_arrays(lat, frame, u, v, phi), span, lat.n_nodes(), scratch.rings.data(),
        scratch.ring_size, fu, fv, fphi);
}

void node_frame_force_at(const Lattice& lat, NodeFrame frame, const int* nodes, std::size_t count,
                         const double* u, const double* v, const double* phi, double* fu,
                         double* fv, double* fphi) {
  const SweepArrays A = node_frame_arrays(lat, frame, u, v, phi);
  for (std::size_t k = 0; k < count; ++k) node_force(A, nodes[k], fu, fv, fphi);
}

#else  // no AVX2 build: node_frame_sweep_applies() is false and these are never called

void node_frame_sweep(const Lattice&, NodeFrame, const double*, const double*, const double*,
                      double*, double*, double*, NodeFrameSweepScratch&) {}
void node_frame_force_at(const Lattice&, NodeFrame, const int*, std::size_t, const double*,
                         const double*, const double*, double*, double*, double*) {}

#endif

}  // namespace lsma::detail
