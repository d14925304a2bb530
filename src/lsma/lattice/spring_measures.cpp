#include "lsma/lattice/spring_measures.hpp"

#include <cmath>

namespace lsma {

SpringMeasures spring_measures(const Lattice& lat, const double* u, const double* v,
                               const double* phi) {
  const auto& sp = lat.springs;
  const auto& nd = lat.nodes;
  const int m = sp.size();
  SpringMeasures out;
  for (auto* a :
       {&out.normal_strain, &out.shear_strain, &out.normal_force, &out.shear_force, &out.moment_i})
    a->assign(m, 0.0);
  for (int s = 0; s < m; ++s) {
    const int i = sp.i[s], j = sp.j[s];
    const double len = sp.length0[s];
    const double nx = (nd.x0[j] - nd.x0[i]) / len, ny = (nd.y0[j] - nd.y0[i]) / len;
    const double du = u[j] - u[i], dv = v[j] - v[i], dphi = phi[j] - phi[i];
    out.normal_strain[s] = (du * nx + dv * ny) / len;
    out.shear_strain[s] = (-du * ny + dv * nx) / len - 0.5 * (phi[i] + phi[j]);
    if (sp.state[s] != SpringState::intact) continue;
    const double* S = &sp.block[9 * static_cast<std::size_t>(s)];
    // The force on node i as the lattice's linear forces take it (node-frame form for opt).
    const bool framed = lat.node_frame_forces;
    const double ei = framed ? du + phi[i] * ny * len : du,
                 fi = framed ? dv - phi[i] * nx * len : dv;
    const double fx = S[0] * ei + S[1] * fi + S[2] * dphi;
    const double fy = S[3] * ei + S[4] * fi + S[5] * dphi;
    out.normal_force[s] = fx * nx + fy * ny;
    out.shear_force[s] = -fx * ny + fy * nx;
    out.moment_i[s] = S[6] * ei + S[7] * fi + S[8] * dphi;
  }
  return out;
}

}  // namespace lsma
