// The ANDES membrane triangle with corner drilling freedoms (Felippa and Militello's
// assumed-natural-deviatoric-strain template), and its optimal instance OPT (C. A. Felippa,
// "A study of optimal membrane triangles with drilling freedoms", CMAME 192 (2003)
// 2125-2168). Same nine DOFs as Allman's triangle, (u, v, phi) per corner, phi counter-
// clockwise positive, corners counter-clockwise; docs/opt.md explains the model.
//
//   K = K_b + K_h
//   K_b = V B^T D B                    basic stiffness: B = L^T / V, L the force-lumping
//                                      matrix of a constant stress, whose corner-moment rows
//                                      scale with alpha_b; V = A t
//   K_h = 3/4 beta0 V T^T (Q4^T E Q4 + Q5^T E Q5 + Q6^T E Q6) T
//                                      higher-order stiffness on the deviatoric corner
//                                      rotations phi_k - omega_0 (T: 3x9, omega_0 the CST
//                                      rotation); E = Te^T D Te in natural (edge) strains;
//                                      Q1..Q3 map them to the corner natural strains, built
//                                      from beta1..beta9; Q4..Q6 are their edge-midpoint means.
//
// Unlike Allman's element, the uniform-phi mode (u = v = 0, phi = c) is not in the null space
// (its deviatoric rotations are c): K has rank 6, null space the translations and the rigid
// rotation with phi = theta.
#pragma once

#include <array>

#include "lsma/fem/elements.hpp"

namespace lsma {

/// The free parameters of the ANDES template (Felippa 2003, Sec. 4-5).
struct AndesSignature {
  double alpha_b = 0.0;          // scales the corner moments of the force lumping
  double beta0 = 0.0;            // scales the higher-order stiffness
  std::array<double, 9> beta{};  // beta1..beta9, the corner natural-strain weights
};

/// OPT's alpha_b: its corner moments of a constant stress are 3/2 of Allman's.
inline constexpr double opt_alpha_b = 1.5;

/// OPT (Felippa 2003, Eq. 42): alpha_b = 3/2, beta1..9 = 1, 2, 1, 0, 1, -1, -1, -1, -2,
/// beta0 = (1 - 4 nu^2) / 2 floored at 0.01, nu the in-plane Poisson ratio of D, D(0,1)/D(0,0)
/// (nu in plane stress, nu / (1 - nu) in plane strain: the element sees only D).
AndesSignature opt_signature(const Eigen::Matrix3d& D);

/// alpha_b = 0, beta0 = 1, beta1..9 = 0: the basic stiffness loses its corner moments (it is
/// the CST's) and the higher-order stiffness vanishes whatever beta0 (all Q are 0), so K is the
/// CST matrix with zero phi rows and columns (no drilling stiffness at all).
AndesSignature cst_signature();

/// The 3x9 matrix of the deviatoric corner rotations phi_k - omega_0 (Felippa's T_theta_u).
Eigen::Matrix<double, 3, 9> andes_deviatoric_rotations(const Corners& c);

/// The 3x3 "strain-gauge rosette" Te: Cartesian strains (exx, eyy, gxy) = Te (natural strains
/// along the edges 2-1, 3-2, 1-3).
Eigen::Matrix3d andes_rosette(const Corners& c);

/// Q1, Q2, Q3: natural strains at corner k = Q_k (deviatoric corner rotations).
std::array<Eigen::Matrix3d, 3> andes_corner_strain_matrices(const Corners& c,
                                                            const AndesSignature& sig);

/// B = L^T / V: the mean strain of the element from its nine DOFs.
Eigen::Matrix<double, 3, 9> andes_basic_strain(const Corners& c, double alpha_b);

Matrix9d andes_basic_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness,
                               double alpha_b);
Matrix9d andes_higher_order_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness,
                                      const AndesSignature& sig);
/// K_b + K_h of the template with the given signature.
Matrix9d andes_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness,
                         const AndesSignature& sig);
/// The OPT element: andes_stiffness with opt_signature(D).
Matrix9d opt_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness);

}  // namespace lsma
