#include "lsma/forces/element_corotated_forces.hpp"

#include <algorithm>
#include <utility>

#include "lsma/core/deterministic_sum.hpp"

namespace lsma {

double max_corotated_edge_strain(const ElementBlocks& eb, const NodeArrays& nodes, const double* u,
                                 const double* v) {
  double worst = 0;
  for (std::size_t e = 0; e < eb.tri.size(); ++e) {
    const auto& t = eb.tri[e];
    const double A11 = nodes.x0[t[1]] - nodes.x0[t[0]], A12 = nodes.x0[t[2]] - nodes.x0[t[0]];
    const double A21 = nodes.y0[t[1]] - nodes.y0[t[0]], A22 = nodes.y0[t[2]] - nodes.y0[t[0]];
    const double det = A11 * A22 - A12 * A21;
    const double b11 = A11 + u[t[1]] - u[t[0]], b12 = A12 + u[t[2]] - u[t[0]];
    const double b21 = A21 + v[t[1]] - v[t[0]], b22 = A22 + v[t[2]] - v[t[0]];
    const double F11 = (b11 * A22 - b12 * A21) / det, F12 = (-b11 * A12 + b12 * A11) / det;
    const double F21 = (b21 * A22 - b22 * A21) / det, F22 = (-b21 * A12 + b22 * A11) / det;
    const double w = std::atan2(F21 - F12, F11 + F22), c = std::cos(w), s = std::sin(w);
    for (int k = 0; k < 3; ++k) {
      if (eb.broken[3 * e + k]) continue;
      const int a = t[k], b = t[(k + 1) % 3];
      const double X = nodes.x0[b] - nodes.x0[a], Y = nodes.y0[b] - nodes.y0[a];
      const double ex = X + u[b] - u[a], ey = Y + v[b] - v[a];
      worst =
          std::max(worst, std::hypot(c * ex + s * ey - X, -s * ex + c * ey - Y) / std::hypot(X, Y));
    }
  }
  return worst;
}

namespace {
// v^T S w of a 3x3 block S (row-major).
inline double form(const double* S, const double* v, const double* w) {
  double r = 0;
  for (int p = 0; p < 3; ++p)
    r += v[p] * (S[3 * p] * w[0] + S[3 * p + 1] * w[1] + S[3 * p + 2] * w[2]);
  return r;
}

// 1/2 dhat^T K_e dhat of triangle e for the models whose K_e annihilates a uniform phi as well
// (block rows summing to zero, !eb.phi_offsets): the rotations are taken relative to corner 0
// like the translations, dhat_0 = 0, and omega_e drops out. With K_aa = -sum_{b != a} K_ab and
// K_ba = K_ab^T, dhat^T K_e dhat = sum_{a < b} (dhat_a^T S_ab dhat_a + dhat_b^T S_ab dhat_b -
// 2 dhat_a^T S_ab dhat_b), S_ab = -K_ab: three of the six blocks, (0,1), (0,2) and (1,2); with
// dhat_0 = 0 the first two give dhat_b^T S_0b dhat_b, the third (D = dhat_2 - dhat_1)
// D^T S_12 dhat_2 - dhat_1^T S_12 D. Two parts, so that the sum can take the rotations of a
// batch of triangles first (below): the rotation (c, s, cos - 1) of triangle e, and the energy
// in it (c = 1, s = cos - 1 = 0: no frame, 1/2 d_e^T K_e d_e).
struct Rotation {
  double c = 1.0, s = 0.0, c_minus_1 = 0.0;
};
inline Rotation rotation_without_offsets(const ElementBlocks& eb, const NodeArrays& nodes,
                                         std::size_t e, const double* u, const double* v) {
  const auto& t = eb.tri[e];
  const int i0 = t[0], i1 = t[1], i2 = t[2];
  const double* x0 = nodes.x0.data();
  const double* y0 = nodes.y0.data();
  double y, x;
  corotation_arguments(x0[i1] - x0[i0], x0[i2] - x0[i0], y0[i1] - y0[i0], y0[i2] - y0[i0],
                       u[i1] - u[i0], u[i2] - u[i0], v[i1] - v[i0], v[i2] - v[i0], y, x);
  Rotation r;
  rotation_of_arguments(y, x, r.c, r.s, r.c_minus_1);
  return r;
}
inline double energy_without_offsets(const ElementBlocks& eb, const NodeArrays& nodes,
                                     std::size_t e, const double* u, const double* v,
                                     const double* phi, const Rotation& r) {
  const auto& t = eb.tri[e];
  const int i0 = t[0], i1 = t[1], i2 = t[2];
  const double* x0 = nodes.x0.data();
  const double* y0 = nodes.y0.data();
  const double X1 = x0[i1] - x0[i0], X2 = x0[i2] - x0[i0];
  const double Y1 = y0[i1] - y0[i0], Y2 = y0[i2] - y0[i0];
  const double du1 = u[i1] - u[i0], du2 = u[i2] - u[i0];
  const double dv1 = v[i1] - v[i0], dv2 = v[i2] - v[i0];
  const double c = r.c, s = r.s, cm1 = r.c_minus_1;
  // R^T (x_a - x_0) - (X_a - X_0), with cos - 1 taken apart from the reference edge
  const double d1[3] = {cm1 * X1 + s * Y1 + c * du1 + s * dv1,
                        -s * X1 + cm1 * Y1 - s * du1 + c * dv1, phi[i1] - phi[i0]};
  const double d2[3] = {cm1 * X2 + s * Y2 + c * du2 + s * dv2,
                        -s * X2 + cm1 * Y2 - s * du2 + c * dv2, phi[i2] - phi[i0]};
  const double D[3] = {d2[0] - d1[0], d2[1] - d1[1], d2[2] - d1[2]};
  const double* S = &eb.block[54 * e];
  return 0.5 *
         (form(S, d1, d1) + form(S + 9, d2, d2) + (form(S + 27, D, d2) - form(S + 27, d1, D)));
}

// 1/2 dhat^T K_e dhat of triangle e, in its co-rotated frame or (corotated = false) in the
// global one, where dhat is the displacement itself: 1/2 d_e^T K_e d_e.
double triangle_energy(const ElementBlocks& eb, const NodeArrays& nodes, std::size_t e,
                       const double* u, const double* v, const double* phi, bool corotated) {
  if (!eb.phi_offsets)
    return energy_without_offsets(
        eb, nodes, e, u, v, phi,
        corotated ? rotation_without_offsets(eb, nodes, e, u, v) : Rotation{});
  const auto& t = eb.tri[e];
  const CorotatedFrame<double> fr =
      corotated ? corotated_frame(eb, nodes, e, u, v) : CorotatedFrame<double>{0.0, 1.0, 0.0, 0.0};
  // The corners' co-rotated displacements: translation relative to corner 0 (K_e annihilates
  // a translation), R^T (x_a - x_0) - (X_a - X_0); rotation phi_a - omega_e.
  double dhat[3][3] = {};
  for (int a = 1; a < 3; ++a) {
    const double X = nodes.x0[t[a]] - nodes.x0[t[0]], Y = nodes.y0[t[a]] - nodes.y0[t[0]];
    const double dx = u[t[a]] - u[t[0]], dy = v[t[a]] - v[t[0]];
    dhat[a][0] = fr.c_minus_1 * X + fr.s * Y + fr.c * dx + fr.s * dy;
    dhat[a][1] = -fr.s * X + fr.c_minus_1 * Y - fr.s * dx + fr.c * dy;
  }
  const double* S = &eb.block[54 * e];
  // opt: (phi_0 - omega_e brought into [-pi, pi], the other corners by their differences from
  // corner 0, which the blocks see as they are; remainder leaves a value within [-pi, pi] as
  // it is.)
  double o0 = phi[t[0]] - fr.omega;
  if (!(std::abs(o0) <= M_PI)) o0 = frame_offset(phi[t[0]], fr.omega);
  for (int a = 0; a < 3; ++a) dhat[a][2] = o0 + (phi[t[a]] - phi[t[0]]);
  // The frame forces g_a = sum_b S^e_ab [D_ab; phi_b - phi_a] + the offsets, as in
  // element_corotated_forces: g = -K_e dhat.
  static constexpr int pairs[6][2] = {{0, 1}, {0, 2}, {1, 0}, {1, 2}, {2, 0}, {2, 1}};
  double g[3][3] = {};
  for (int k = 0; k < 6; ++k) {
    const int a = pairs[k][0], b = pairs[k][1];
    const double X = nodes.x0[t[b]] - nodes.x0[t[a]], Y = nodes.y0[t[b]] - nodes.y0[t[a]];
    const double d0 = dhat[b][0] - dhat[a][0] + dhat[a][2] * Y;
    const double d1 = dhat[b][1] - dhat[a][1] - dhat[a][2] * X;
    const double d2 = phi[t[b]] - phi[t[a]];
    const double* B = S + 9 * k;
    for (int p = 0; p < 3; ++p) g[a][p] += B[3 * p] * d0 + B[3 * p + 1] * d1 + B[3 * p + 2] * d2;
  }
  double w = 0;
  for (int a = 0; a < 3; ++a)
    for (int p = 0; p < 3; ++p) w += g[a][p] * dhat[a][p];
  return -0.5 * w;
}
}  // namespace

double triangle_corotated_energy(const ElementBlocks& eb, const NodeArrays& nodes, std::size_t e,
                                 const double* u, const double* v, const double* phi) {
  return triangle_energy(eb, nodes, e, u, v, phi, true);
}

double triangle_linear_energy(const ElementBlocks& eb, const NodeArrays& nodes, std::size_t e,
                              const double* u, const double* v, const double* phi) {
  return triangle_energy(eb, nodes, e, u, v, phi, false);
}

// The ledger takes this at every output row of a fracture run: at 1e6 nodes, 2e6 triangles
// with a square root and a division each (an atan2 as well for opt) and three of their six
// blocks read (all six for opt). Summed exactly (core/deterministic_sum.hpp), so the value is the
// same for any thread count or split of the triangles, and each term is
// triangle_corotated_energy's. Without offsets the
// rotations of a batch of triangles are taken first and their energies after: a triangle's
// chain of dependent operations (gather, square root, division, energy) is longer than the
// processor can overlap with the next triangle's, the rotations of a batch are not.
ExactSum element_corotated_energy_sum(const ElementBlocks& eb, const NodeArrays& nodes,
                                      const double* u, const double* v, const double* phi,
                                      const double* weight, const std::vector<int>* triangles) {
  const int n = triangles ? static_cast<int>(triangles->size()) : eb.n_tris();
  auto id = [&](int k) { return triangles ? (*triangles)[k] : k; };
  if (eb.phi_offsets)
    return deterministic_chunked_exact_sum(n, [&](int first, int last, ExactSum& sum) {
      for (int k = first; k < last; ++k) {
        const int e = id(k);
        const double w = weight ? weight[e] : 1.0;
        if (w != 0.0) sum.add(w * triangle_corotated_energy(eb, nodes, e, u, v, phi));
      }
    });
  return deterministic_chunked_exact_sum(n, [&](int first, int last, ExactSum& sum) {
    constexpr int batch = 16;
    Rotation r[batch];
    for (int b = first; b < last; b += batch) {
      const int m = std::min(batch, last - b);
      for (int k = 0; k < m; ++k) r[k] = rotation_without_offsets(eb, nodes, id(b + k), u, v);
      for (int k = 0; k < m; ++k) {
        const int e = id(b + k);
        const double w = weight ? weight[e] : 1.0;
        if (w != 0.0) sum.add(w * energy_without_offsets(eb, nodes, e, u, v, phi, r[k]));
      }
    }
  });
}

double element_corotated_energy(const ElementBlocks& eb, const NodeArrays& nodes, const double* u,
                                const double* v, const double* phi, const double* weight) {
  return element_corotated_energy_sum(eb, nodes, u, v, phi, weight, nullptr).value();
}

void sync_broken_edges(ElementBlocks& eb, const Lattice& lat) {
  eb.broken.assign(3 * eb.tri.size(), 0);
  for (std::size_t e = 0; e < eb.tri.size(); ++e)
    for (int k = 0; k < 3; ++k)
      eb.broken[3 * e + k] = lat.springs.state[eb.spring[e][k]] != SpringState::intact ? 1 : 0;
}

}  // namespace lsma
