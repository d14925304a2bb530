#include "lsma/forces/linear_kernel.hpp"

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <string_view>

#include "lsma/forces/avx2_block_sums.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace lsma {

namespace {

struct SpringForceArrays {
  explicit SpringForceArrays(const Lattice& lat)
      : si(lat.springs.i.data()),
        sj(lat.springs.j.data()),
        block(lat.springs.block.data()),
        state(lat.springs.state.data()),
        offset(lat.adjacency.offset.data()),
        slot(lat.adjacency.slot.data()),
        x0(lat.nodes.x0.data()),
        y0(lat.nodes.y0.data()) {}
  const int* si;
  const int* sj;
  const double* block;
  const SpringState* state;
  const int* offset;
  const int* slot;
  const double* x0;  // reference positions, for the node-frame form
  const double* y0;
};

// Forces on node a, summed over its slots in CSR order, reading each spring's block and the
// displacement of its other end b:
//   a = i:  f_a += S (d_b - d_a),      a = j:  f_a -= S^T (d_a - d_b).
// With SSE2 (every x86-64) the (u, v) pair goes through one 2-lane register; each lane does
// exactly the scalar operations in the scalar order (no FMA on this baseline), so both paths
// give the same bits.
void node_spring_forces(const SpringForceArrays& L, const double* __restrict u,
                        const double* __restrict v, const double* __restrict phi,
                        double* __restrict fu, double* __restrict fv, double* __restrict fphi,
                        int a) {
  const double pa = phi[a];
  double z = 0.0;
  const int end = L.offset[a + 1];
#if defined(__SSE2__)
  const __m128d da = _mm_set_pd(v[a], u[a]);
  __m128d xy = _mm_setzero_pd();
  for (int k = L.offset[a]; k < end; ++k) {
    const int sl = L.slot[k];
    const int s = sl >> 1;
    if (L.state[s] != SpringState::intact) continue;
    const double* S = L.block + 9 * static_cast<std::size_t>(s);
    if (sl & 1) {  // a is node j: (x, y) -= d0 (S0, S1) + d1 (S3, S4) + d2 (S6, S7)
      const int b = L.si[s];
      const __m128d d = _mm_sub_pd(da, _mm_loadh_pd(_mm_load_sd(u + b), v + b));
      const double d0 = _mm_cvtsd_f64(d), d2 = pa - phi[b];
      const __m128d d1 = _mm_unpackhi_pd(d, d);
      const __m128d t = _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_loadu_pd(S), _mm_unpacklo_pd(d, d)),
                                              _mm_mul_pd(_mm_loadu_pd(S + 3), d1)),
                                   _mm_mul_pd(_mm_loadu_pd(S + 6), _mm_set1_pd(d2)));
      xy = _mm_sub_pd(xy, t);
      z -= S[2] * d0 + S[5] * _mm_cvtsd_f64(d1) + S[8] * d2;
    } else {  // a is node i: (x, y) += d0 (S0, S3) + d1 (S1, S4) + d2 (S2, S5)
      const int b = L.sj[s];
      const __m128d d = _mm_sub_pd(_mm_loadh_pd(_mm_load_sd(u + b), v + b), da);
      const double d0 = _mm_cvtsd_f64(d), d2 = phi[b] - pa;
      const __m128d d1 = _mm_unpackhi_pd(d, d);
      const __m128d c0 = _mm_loadh_pd(_mm_load_sd(S), S + 3);
      const __m128d c1 = _mm_loadh_pd(_mm_load_sd(S + 1), S + 4);
      const __m128d c2 = _mm_loadh_pd(_mm_load_sd(S + 2), S + 5);
      const __m128d t =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(c0, _mm_unpacklo_pd(d, d)), _mm_mul_pd(c1, d1)),
                     _mm_mul_pd(c2, _mm_set1_pd(d2)));
      xy = _mm_add_pd(xy, t);
      z += S[6] * d0 + S[7] * _mm_cvtsd_f64(d1) + S[8] * d2;
    }
  }
  _mm_store_sd(fu + a, xy);
  _mm_storeh_pd(fv + a, xy);
#else
  const double ua = u[a], va = v[a];
  double x = 0.0, y = 0.0;
  for (int k = L.offset[a]; k < end; ++k) {
    const int sl = L.slot[k];
    const int s = sl >> 1;
    if (L.state[s] != SpringState::intact) continue;
    const double* S = L.block + 9 * static_cast<std::size_t>(s);
    if (sl & 1) {  // a is node j
      const int b = L.si[s];
      const double d0 = ua - u[b], d1 = va - v[b], d2 = pa - phi[b];
      x -= S[0] * d0 + S[3] * d1 + S[6] * d2;
      y -= S[1] * d0 + S[4] * d1 + S[7] * d2;
      z -= S[2] * d0 + S[5] * d1 + S[8] * d2;
    } else {  // a is node i
      const int b = L.sj[s];
      const double d0 = u[b] - ua, d1 = v[b] - va, d2 = phi[b] - pa;
      x += S[0] * d0 + S[1] * d1 + S[2] * d2;
      y += S[3] * d0 + S[4] * d1 + S[5] * d2;
      z += S[6] * d0 + S[7] * d1 + S[8] * d2;
    }
  }
  fu[a] = x;
  fv[a] = y;
#endif
  fphi[a] = z;
}

#if defined(__x86_64__) && defined(__GNUC__)
#define LSMA_SPRING_FORCES_AVX2 1
// The same forces with AVX2 and FMA, for CPUs that have them (chosen once at run time). One
// 4-lane register holds (x, y, z, -) of a 3-vector; a block row is one (masked) load.
//   a = i:  f_a += S D:  row r of S times D, lane by lane, summed over the slots; the lanes of
//           each row are added once at the end (three horizontal sums per node);
//   a = j:  f_a += S^T D = sum_r D_r (row r of S),  with D = d_b - d_a.
// Each node's sum still has one fixed order, so results do not depend on the thread count;
// they differ from the SSE2 path in the last bits (fused multiply-adds, another order).
// sum_r D_r (row r of S): the term S^T D of a spring at its node j, rows s0, s1, s2.
__attribute__((target("avx2,fma"))) inline __m256d j_side_term_avx2(__m256d s0, __m256d s1,
                                                                    __m256d s2, double d0,
                                                                    double d1, double d2) {
  __m256d t = _mm256_mul_pd(s0, _mm256_set1_pd(d0));
  t = _mm256_fmadd_pd(s1, _mm256_set1_pd(d1), t);
  return _mm256_fmadd_pd(s2, _mm256_set1_pd(d2), t);
}

// Node a's force from its i-side row sums and its j-side sum (detail::node_sum).
__attribute__((target("avx2,fma"))) inline void store_node_force_avx2(
    __m256d r0, __m256d r1, __m256d r2, __m256d fj, double* __restrict fu, double* __restrict fv,
    double* __restrict fphi, int a) {
  const detail::NodeSum f = detail::node_sum(r0, r1, r2, fj);
  _mm_store_sd(fu + a, f.xy);
  _mm_storeh_pd(fv + a, f.xy);
  fphi[a] = f.z;
}

__attribute__((target("avx2,fma"))) inline void node_spring_forces_avx2(
    const SpringForceArrays& L, const double* __restrict u, const double* __restrict v,
    const double* __restrict phi, double* __restrict fu, double* __restrict fv,
    double* __restrict fphi, int a) {
  const double ua = u[a], va = v[a], pa = phi[a];
  const __m256d da = _mm256_set_pd(0.0, pa, va, ua);
  const __m256i first3 = _mm256_set_epi64x(0, -1, -1, -1);
  __m256d r0 = _mm256_setzero_pd(), r1 = _mm256_setzero_pd(), r2 = _mm256_setzero_pd();
  __m256d fj = _mm256_setzero_pd();
  const int end = L.offset[a + 1];
  for (int k = L.offset[a]; k < end; ++k) {
    const int sl = L.slot[k];
    const int s = sl >> 1;
    if (L.state[s] != SpringState::intact) continue;
    const double* S = L.block + 9 * static_cast<std::size_t>(s);
    const __m256d s0 = _mm256_loadu_pd(S), s1 = _mm256_loadu_pd(S + 3);
    const __m256d s2 = _mm256_maskload_pd(S + 6, first3);  // no read past the last block
    if (sl & 1) {                                          // a is node j, b is node i
      const int b = L.si[s];
      // one add per slot on the loop-carried chain
      fj = _mm256_add_pd(fj, j_side_term_avx2(s0, s1, s2, u[b] - ua, v[b] - va, phi[b] - pa));
    } else {  // a is node i, b is node j
      const int b = L.sj[s];
      const __m256d d = _mm256_sub_pd(_mm256_set_pd(0.0, phi[b], v[b], u[b]), da);
      r0 = _mm256_fmadd_pd(s0, d, r0);
      r1 = _mm256_fmadd_pd(s1, d, r1);
      r2 = _mm256_fmadd_pd(s2, d, r2);
    }
  }
  store_node_force_avx2(r0, r1, r2, fj, fu, fv, fphi, a);
}

__attribute__((target("avx2,fma"))) void spring_forces_avx2(const SpringForceArrays& L,
                                                            const double* u, const double* v,
                                                            const double* phi, double* fu,
                                                            double* fv, double* fphi, int n) {
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) node_spring_forces_avx2(L, u, v, phi, fu, fv, fphi, a);
}

// The same at the listed nodes only, serial.
__attribute__((target("avx2,fma"))) void spring_forces_avx2_at(const SpringForceArrays& L,
                                                               const std::vector<int>& nodes,
                                                               const double* u, const double* v,
                                                               const double* phi, double* fu,
                                                               double* fv, double* fphi) {
  for (int a : nodes) node_spring_forces_avx2(L, u, v, phi, fu, fv, fphi, a);
}

// j-side term of spring s at its node j, from D = d_j - d_i: S^T (-D) = -j_side_term(D),
// with the bits of the node loop's term at node j (negation is exact), subtracted from j's
// entry of the ring (4 lanes per node).
__attribute__((target("avx2,fma"))) inline void subtract_j_side(double* __restrict entry,
                                                                __m256d s0, __m256d s1, __m256d s2,
                                                                double du, double dv, double dp) {
  _mm256_storeu_pd(entry,
                   _mm256_sub_pd(_mm256_loadu_pd(entry), j_side_term_avx2(s0, s1, s2, du, dv, dp)));
}

// The same forces as spring_forces_avx2, bit for bit, with each spring visited once instead
// of from both ends. Needs the springs sorted by i (adjacency.first_as_i) and i < j. Nodes
// are swept in order; node a's springs as node i are contiguous: their i-side terms go to
// a's registers, their j-side terms to a ring of per-node accumulators (`ring_size` > the
// largest j - i, so a ring stays in L1/L2), which node j reads when its turn comes. Node j
// receives its j-side terms in increasing spring id and its i-side terms are summed as in
// node_spring_forces_avx2, so the bits are those of the node loop.
// Threads: thread t owns nodes [begin, end) and writes only their forces. The springs of the
// `span` nodes before `begin` that reach into [begin, end) are computed again by thread t
// first (their j-side terms only), so every node's sum has the one order it has on one
// thread: the results do not depend on the thread count.
__attribute__((target("avx2,fma"))) void spring_sweep_avx2(
    const SpringForceArrays& L, const int* __restrict first, int span, const double* __restrict u,
    const double* __restrict v, const double* __restrict phi, double* __restrict fu,
    double* __restrict fv, double* __restrict fphi, int n, double* rings, int ring_size) {
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), t = omp_get_thread_num();
    const int begin = static_cast<int>(static_cast<long long>(n) * t / threads);
    const int end = static_cast<int>(static_cast<long long>(n) * (t + 1) / threads);
    double* __restrict ring = rings + 4 * static_cast<std::size_t>(ring_size) * t;
    const int mask = ring_size - 1;
    const __m256i first3 = _mm256_set_epi64x(0, -1, -1, -1);
    for (int a = std::max(0, begin - span); a < begin; ++a) {
      const double ua = u[a], va = v[a], pa = phi[a];
      for (int s = first[a]; s < first[a + 1]; ++s) {
        const int b = L.sj[s];
        if (b < begin || b >= end || L.state[s] != SpringState::intact) continue;
        const double* S = L.block + 9 * static_cast<std::size_t>(s);
        subtract_j_side(ring + 4 * (b & mask), _mm256_loadu_pd(S), _mm256_loadu_pd(S + 3),
                        _mm256_maskload_pd(S + 6, first3), u[b] - ua, v[b] - va, phi[b] - pa);
      }
    }
    for (int a = begin; a < end; ++a) {
      const double ua = u[a], va = v[a], pa = phi[a];
      __m256d r0 = _mm256_setzero_pd(), r1 = _mm256_setzero_pd(), r2 = _mm256_setzero_pd();
      for (int s = first[a]; s < first[a + 1]; ++s) {
        if (L.state[s] != SpringState::intact) continue;
        const int b = L.sj[s];
        const double* S = L.block + 9 * static_cast<std::size_t>(s);
        const __m256d s0 = _mm256_loadu_pd(S), s1 = _mm256_loadu_pd(S + 3);
        const __m256d s2 = _mm256_maskload_pd(S + 6, first3);  // no read past the last block
        const double du = u[b] - ua, dv = v[b] - va, dp = phi[b] - pa;
        const __m256d d = _mm256_set_pd(0.0, dp, dv, du);
        r0 = _mm256_fmadd_pd(s0, d, r0);
        r1 = _mm256_fmadd_pd(s1, d, r1);
        r2 = _mm256_fmadd_pd(s2, d, r2);
        if (b < end) subtract_j_side(ring + 4 * (b & mask), s0, s1, s2, du, dv, dp);
      }
      double* entry = ring + 4 * (a & mask);  // fj: a's j-side sum
      const __m256d fj = _mm256_loadu_pd(entry);
      _mm256_storeu_pd(entry, _mm256_setzero_pd());  // free for node a + ring_size
      store_node_force_avx2(r0, r1, r2, fj, fu, fv, fphi, a);
    }
  }
}

// LSMA_KERNEL=sse2 in the environment keeps the SSE2 path on an AVX2 machine, e.g. to get
// the same bits as on a CPU without AVX2 (docs/dynamics.md, "Determinism").
bool cpu_has_avx2_fma() {
  static const bool yes =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
      !(std::getenv("LSMA_KERNEL") && std::string_view(std::getenv("LSMA_KERNEL")) == "sse2");
  return yes;
}
#endif

// The node-frame form (opt; forces/reference_forces.hpp): the relative displacement seen at node a
// gains phi_a (Y_ij, -X_ij) for the chord i -> j, i.e. phi_a (y0_b - y0_a, -(x0_b - x0_a)) in the
// orientation of d_b - d_a. Scalar code; lsma and cst keep the tuned kernel above.
void node_spring_forces_framed(const SpringForceArrays& L, const double* __restrict u,
                               const double* __restrict v, const double* __restrict phi,
                               double* __restrict fu, double* __restrict fv,
                               double* __restrict fphi, int a) {
  const double ua = u[a], va = v[a], pa = phi[a], xa = L.x0[a], ya = L.y0[a];
  double x = 0.0, y = 0.0, z = 0.0;
  const int end = L.offset[a + 1];
  for (int k = L.offset[a]; k < end; ++k) {
    const int sl = L.slot[k];
    const int s = sl >> 1;
    if (L.state[s] != SpringState::intact) continue;
    const double* S = L.block + 9 * static_cast<std::size_t>(s);
    const int b = (sl & 1) ? L.si[s] : L.sj[s];
    // d_b - d_a as seen from a
    const double e0 = u[b] - ua + pa * (L.y0[b] - ya), e1 = v[b] - va - pa * (L.x0[b] - xa),
                 e2 = phi[b] - pa;
    if (sl & 1) {  // a is node j: f_j -= S^T (d_j - d_i + ...) = S^T e
      x += S[0] * e0 + S[3] * e1 + S[6] * e2;
      y += S[1] * e0 + S[4] * e1 + S[7] * e2;
      z += S[2] * e0 + S[5] * e1 + S[8] * e2;
    } else {  // a is node i: f_i += S e
      x += S[0] * e0 + S[1] * e1 + S[2] * e2;
      y += S[3] * e0 + S[4] * e1 + S[5] * e2;
      z += S[6] * e0 + S[7] * e1 + S[8] * e2;
    }
  }
  fu[a] = x;
  fv[a] = y;
  fphi[a] = z;
}

}  // namespace

bool SpringForceKernel::avx2_available() {
#if defined(LSMA_SPRING_FORCES_AVX2)
  return cpu_has_avx2_fma();
#else
  return false;
#endif
}

void SpringForceKernel::compute(const Lattice& lat, const double* u, const double* v,
                                const double* phi, double* fu, double* fv, double* fphi) {
  const SpringForceArrays arrays(lat);
  const int n = lat.n_nodes();
  if (lat.node_frame_forces) {
#pragma omp parallel for schedule(static)
    for (int a = 0; a < n; ++a) node_spring_forces_framed(arrays, u, v, phi, fu, fv, fphi, a);
    return;
  }
#if defined(LSMA_SPRING_FORCES_AVX2)
  if (instructions_ != KernelInstructions::sse2 && cpu_has_avx2_fma()) {
    const auto& adj = lat.adjacency;
    if (instructions_ == KernelInstructions::best && !adj.first_as_i.empty() &&
        adj.max_span < max_sweep_span) {
      int ring_size = 1;
      while (ring_size <= adj.max_span) ring_size *= 2;
      const std::size_t needed = 4 * static_cast<std::size_t>(ring_size) * omp_get_max_threads();
      if (ring_size != ring_size_ ||
          rings_.size() < needed) {  // only when the lattice or thread count grows
        ring_size_ = ring_size;
        rings_.assign(needed, 0.0);
      }
      spring_sweep_avx2(arrays, adj.first_as_i.data(), adj.max_span, u, v, phi, fu, fv, fphi, n,
                        rings_.data(), ring_size_);
      return;
    }
    spring_forces_avx2(arrays, u, v, phi, fu, fv, fphi, n);
    return;
  }
#endif
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n; ++a) node_spring_forces(arrays, u, v, phi, fu, fv, fphi, a);
}

void SpringForceKernel::compute_at(const Lattice& lat, const std::vector<int>& nodes,
                                   const double* u, const double* v, const double* phi, double* fu,
                                   double* fv, double* fphi) const {
  const SpringForceArrays arrays(lat);
  if (lat.node_frame_forces) {
    for (int a : nodes) node_spring_forces_framed(arrays, u, v, phi, fu, fv, fphi, a);
    return;
  }
#if defined(LSMA_SPRING_FORCES_AVX2)
  if (instructions_ != KernelInstructions::sse2 && cpu_has_avx2_fma()) {
    spring_forces_avx2_at(arrays, nodes, u, v, phi, fu, fv, fphi);
    return;
  }
#endif
  for (int a : nodes) node_spring_forces(arrays, u, v, phi, fu, fv, fphi, a);
}

}  // namespace lsma
