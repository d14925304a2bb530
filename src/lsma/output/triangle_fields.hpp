// The fields of the triangles that the VTU shows (docs/deck.md, "Outputs"), per triangle e
// from its corners' displacements (u, v) alone (the CST strain of the corners; the rotations
// phi, which Allman's and opt's fields also carry, are not read):
//   strain eps_e: the symmetric part of  D_e A_e^-1,  A_e = [X_1 - X_0, X_2 - X_0] the reference
//     edges and D_e = [D_01, D_02] the edges' relative displacements measured as the element
//     co-rotated forces measure them (forces/element_corotated_forces.hpp):
//       D_0b = R(omega_e)^T (x_b - x_0) - (X_b - X_0),
//     omega_e the rotation of the polar decomposition F = R U of the triangle's deformation
//     gradient (corotated_frame). Then D_e A_e^-1 = R^T F - I = U - I is symmetric: eps_e is
//     the Biot strain, objective (zero under any rigid motion), and its largest principal value
//     is lambda_1 - 1, the equivalent strain of the softening law (fracture/softening.hpp).
//     Where the run uses the linear springs (small displacements) the frame is the global one,
//     omega_e = 0, and eps_e = (H + H^T) / 2, H the displacement gradient: the small strain.
//   stress sigma_e = (1 - d_e) D_m (eps_xx, eps_yy, 2 eps_xy), D_m the plane stress or strain
//     elasticity of the triangle's material (fem/material.hpp, docs/model.md §2): the stress the
//     damaged triangle carries (the lattice holds (1 - omega) K_e of it; 0 once released).
//   damage d_e: 1 - the fraction of its stiffness the triangle still has in the springs
//     (Fracture::triangle_weights: omega of the softening law, 1 released), 0 without fracture.
// Both tensors are 3x3, row-major (xx xy xz yx yy yz zx zy zz, the layout ParaView reads as
// a tensor), with the out-of-plane normal of the plane state: eps_zz = -nu / (1 - nu)
// (eps_xx + eps_yy) in plane stress (sigma_zz = 0), sigma_zz = nu (sigma_xx + sigma_yy) in
// plane strain (eps_zz = 0); xz, yz, zx, zy are 0.
// Per point: the damage fraction, the mean damage d_e of the triangles at the point
// (unweighted; 0 for a point of no triangle).
#pragma once

#include <array>
#include <vector>

#include "lsma/lattice/element_blocks.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// A material's plane elasticity as the stress needs it: D row-major (stress = D (eps_xx,
/// eps_yy, gamma_xy)), Poisson's ratio and the plane state.
struct PlaneElasticity {
  std::array<double, 9> D{};
  double nu = 0;
  bool plane_strain = false;
};

/// The triangles of a frame: corners (counter-clockwise; only `tri` of the blocks is read),
/// each triangle's region and each region's elasticity. Built once per run (run/vtu_frame.hpp).
struct FrameTriangles {
  ElementBlocks corners;
  std::vector<int> region;                  // per triangle, index into elasticity
  std::vector<PlaneElasticity> elasticity;  // per region
  int size() const { return corners.n_tris(); }
};

struct TriangleFields {
  std::vector<double> strain;        // 9 per triangle
  std::vector<double> stress;        // 9 per triangle
  std::vector<double> damage;        // per triangle
  std::vector<double> point_damage;  // per lattice point
};

/// The fields at displacements (u, v). corotated: measure the strain in each triangle's
/// co-rotated frame (runs with objective forces for large rotations), else in the global frame.
/// weight: per triangle 1 - d_e (Fracture::triangle_weights), or null (intact).
TriangleFields triangle_fields(const FrameTriangles& tris, const NodeArrays& nodes, const double* u,
                               const double* v, bool corotated,
                               const std::vector<double>* weight = nullptr);

/// The strain tensor's in-plane part (eps_xx, eps_yy, eps_xy) of triangle e (see the top).
std::array<double, 3> triangle_strain(const ElementBlocks& eb, const NodeArrays& nodes,
                                      std::size_t e, const double* u, const double* v,
                                      bool corotated);

}  // namespace lsma
