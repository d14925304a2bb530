#include "lsma/output/triangle_fields.hpp"

#include "lsma/core/error.hpp"
#include "lsma/forces/element_corotated_forces.hpp"

namespace lsma {

std::array<double, 3> triangle_strain(const ElementBlocks& eb, const NodeArrays& nodes,
                                      std::size_t e, const double* u, const double* v,
                                      bool corotated) {
  const auto& t = eb.tri[e];
  // The frame: the triangle's co-rotation, or the global frame (c = 1, s = 0).
  double c = 1, s = 0, c_minus_1 = 0;
  if (corotated) {
    const CorotatedFrame<double> fr = corotated_frame(eb, nodes, e, u, v);
    c = fr.c, s = fr.s, c_minus_1 = fr.c_minus_1;
  }
  // D_0b = R^T (X_0b + d_0b) - X_0b for b = 1, 2, with cos - 1 taken apart from the reference
  // edge, as element_corotated_forces forms it.
  double D[2][2];  // D[row][b - 1]
  for (int b = 1; b <= 2; ++b) {
    const double X = nodes.x0[t[b]] - nodes.x0[t[0]], Y = nodes.y0[t[b]] - nodes.y0[t[0]];
    const double dx = u[t[b]] - u[t[0]], dy = v[t[b]] - v[t[0]];
    D[0][b - 1] = c_minus_1 * X + s * Y + c * dx + s * dy;
    D[1][b - 1] = -s * X + c_minus_1 * Y - s * dx + c * dy;
  }
  const double A11 = nodes.x0[t[1]] - nodes.x0[t[0]], A12 = nodes.x0[t[2]] - nodes.x0[t[0]];
  const double A21 = nodes.y0[t[1]] - nodes.y0[t[0]], A22 = nodes.y0[t[2]] - nodes.y0[t[0]];
  const double det = A11 * A22 - A12 * A21;
  const double I11 = A22 / det, I12 = -A12 / det, I21 = -A21 / det, I22 = A11 / det;
  // G = D A^-1 (U - I in the co-rotated frame, H in the global one); eps = (G + G^T) / 2.
  const double G11 = D[0][0] * I11 + D[0][1] * I21, G12 = D[0][0] * I12 + D[0][1] * I22;
  const double G21 = D[1][0] * I11 + D[1][1] * I21, G22 = D[1][0] * I12 + D[1][1] * I22;
  return {G11, G22, 0.5 * (G12 + G21)};
}

TriangleFields triangle_fields(const FrameTriangles& tris, const NodeArrays& nodes, const double* u,
                               const double* v, bool corotated, const std::vector<double>* weight) {
  const int nt = tris.size(), n = nodes.size();
  LSMA_REQUIRE(static_cast<int>(tris.region.size()) == nt, "frame: one region per triangle");
  LSMA_REQUIRE(!weight || static_cast<int>(weight->size()) == nt, "frame: one weight per triangle");
  TriangleFields f;
  f.strain.assign(9 * static_cast<std::size_t>(nt), 0.0);
  f.stress.assign(9 * static_cast<std::size_t>(nt), 0.0);
  f.damage.assign(nt, 0.0);
  f.point_damage.assign(n, 0.0);
  std::vector<int> count(n, 0);
  for (int e = 0; e < nt; ++e) {
    const PlaneElasticity& m = tris.elasticity[tris.region[e]];
    const double w = weight ? (*weight)[e] : 1.0;
    const auto [exx, eyy, exy] = triangle_strain(tris.corners, nodes, e, u, v, corotated);
    const double gxy = 2 * exy;
    const double sxx = w * (m.D[0] * exx + m.D[1] * eyy + m.D[2] * gxy);
    const double syy = w * (m.D[3] * exx + m.D[4] * eyy + m.D[5] * gxy);
    const double sxy = w * (m.D[6] * exx + m.D[7] * eyy + m.D[8] * gxy);
    double* E = &f.strain[9 * static_cast<std::size_t>(e)];
    E[0] = exx, E[1] = E[3] = exy, E[4] = eyy;
    E[8] = m.plane_strain ? 0.0 : -m.nu / (1 - m.nu) * (exx + eyy);
    double* S = &f.stress[9 * static_cast<std::size_t>(e)];
    S[0] = sxx, S[1] = S[3] = sxy, S[4] = syy;
    S[8] = m.plane_strain ? m.nu * (sxx + syy) : 0.0;
    f.damage[e] = 1.0 - w;
    for (int a : tris.corners.tri[e]) {
      f.point_damage[a] += f.damage[e];
      ++count[a];
    }
  }
  for (int a = 0; a < n; ++a)
    if (count[a] > 0) f.point_damage[a] /= count[a];
  return f;
}

}  // namespace lsma
