#include "lsma/dynamics/spring_forces.hpp"

namespace lsma {

void SpringForceKernel::compute(const Lattice& lat, const double* __restrict u, const double* __restrict v,
                                const double* __restrict phi, double* __restrict fu, double* __restrict fv,
                                double* __restrict fphi) {
  const int n = lat.n_nodes();
  const int m = lat.n_springs();
  slots_.resize(6 * static_cast<std::size_t>(m));
  double* __restrict out = slots_.data();
  const int* __restrict si = lat.springs.i.data();
  const int* __restrict sj = lat.springs.j.data();
  const double* __restrict block = lat.springs.block.data();
  const SpringState* __restrict state = lat.springs.state.data();
  const int* __restrict offset = lat.adjacency.offset.data();
  const int* __restrict slot = lat.adjacency.slot.data();

#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int s = 0; s < m; ++s) {
      double* o = out + 6 * static_cast<std::size_t>(s);
      if (state[s] != SpringState::intact) {
        for (int k = 0; k < 6; ++k) o[k] = 0.0;
        continue;
      }
      const int i = si[s], j = sj[s];
      const double* S = block + 9 * static_cast<std::size_t>(s);
      const double d0 = u[j] - u[i], d1 = v[j] - v[i], d2 = phi[j] - phi[i];
      o[0] = S[0] * d0 + S[1] * d1 + S[2] * d2;
      o[1] = S[3] * d0 + S[4] * d1 + S[5] * d2;
      o[2] = S[6] * d0 + S[7] * d1 + S[8] * d2;
      o[3] = -(S[0] * d0 + S[3] * d1 + S[6] * d2);
      o[4] = -(S[1] * d0 + S[4] * d1 + S[7] * d2);
      o[5] = -(S[2] * d0 + S[5] * d1 + S[8] * d2);
    }
#pragma omp for schedule(static)
    for (int a = 0; a < n; ++a) {
      double x = 0.0, y = 0.0, z = 0.0;
      for (int k = offset[a]; k < offset[a + 1]; ++k) {
        const double* o = out + 3 * static_cast<std::size_t>(slot[k]);
        x += o[0];
        y += o[1];
        z += o[2];
      }
      fu[a] = x;
      fv[a] = y;
      fphi[a] = z;
    }
  }
}

}  // namespace lsma
