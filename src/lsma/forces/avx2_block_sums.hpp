// AVX2 pieces shared by the spring sweeps of forces/linear_kernel.cpp and
// forces/node_frame_sweep.cpp: a spring's 3x3 block as three 4-lane rows, and a node's force
// from its row sums. Internal to forces/; every function is compiled for AVX2 + FMA and must
// only be called where SpringForceKernel::avx2_available() holds.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>

namespace lsma::detail {

/// Rows (S0, S1, S2, -), (S3, S4, S5, -), (S6, S7, S8, 0) of a row-major block S: the first two
/// read one value of the next row, which D's zero fourth lane cancels; the last is masked, so
/// nothing past the last block is read.
struct BlockRows {
  __m256d s0, s1, s2;
};
__attribute__((target("avx2,fma"))) inline BlockRows block_rows(const double* S) {
  const __m256i first3 = _mm256_set_epi64x(0, -1, -1, -1);
  return {_mm256_loadu_pd(S), _mm256_loadu_pd(S + 3), _mm256_maskload_pd(S + 6, first3)};
}

/// A node's (x, y) and z from its i-side row sums r0, r1, r2 (S D summed lane by lane; the
/// lanes of each row are added here, their fourth lanes are 0) and its j-side sum fj (x, y, z,
/// -). Both sweeps and their node loops end with it, so they combine the lanes in one order.
struct NodeSum {
  __m128d xy;
  double z;
};
__attribute__((target("avx2,fma"))) inline NodeSum node_sum(__m256d r0, __m256d r1, __m256d r2,
                                                            __m256d fj) {
  const __m256d h01 = _mm256_hadd_pd(r0, r1);  // (r0_0+r0_1, r1_0+r1_1, r0_2+r0_3, r1_2+r1_3)
  const __m256d h2 = _mm256_hadd_pd(r2, r2);   // (r2_0+r2_1, -, r2_2+r2_3, -)
  const __m128d xy = _mm_add_pd(_mm256_castpd256_pd128(h01), _mm256_extractf128_pd(h01, 1));
  const double z =
      _mm_cvtsd_f64(_mm256_castpd256_pd128(h2)) + _mm_cvtsd_f64(_mm256_extractf128_pd(h2, 1));
  return {_mm_add_pd(xy, _mm256_castpd256_pd128(fj)),
          z + _mm_cvtsd_f64(_mm256_extractf128_pd(fj, 1))};
}

}  // namespace lsma::detail

#endif
