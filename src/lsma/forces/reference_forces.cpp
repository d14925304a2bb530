#include "lsma/forces/reference_forces.hpp"

namespace lsma {

NodeFramePhiColumns node_frame_phi_columns(const Lattice& lat, int s) {
  // f_i = S (... + phi_i r) is -K_ii(:, phi) phi_i: K_ii(:, phi) gets -S r; f_j = -S^T (... +
  // phi_j r) gives K_jj(:, phi) += S^T r.
  const int i = lat.springs.i[s], j = lat.springs.j[s];
  const double r0 = lat.nodes.y0[j] - lat.nodes.y0[i], r1 = -(lat.nodes.x0[j] - lat.nodes.x0[i]);
  const double* S = &lat.springs.block[9 * static_cast<std::size_t>(s)];
  NodeFramePhiColumns c{};
  for (int p = 0; p < 3; ++p) {
    c.at_i[p] = -(S[3 * p] * r0 + S[3 * p + 1] * r1);
    c.at_j[p] = S[p] * r0 + S[3 + p] * r1;
  }
  return c;
}

void linear_spring_forces(const Lattice& lat, const double* u, const double* v, const double* phi,
                          double* fu, double* fv, double* fphi) {
  linear_forces_generic(lat, u, v, phi, fu, fv, fphi);
}

}  // namespace lsma
