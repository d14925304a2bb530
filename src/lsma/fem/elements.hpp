// Element stiffness matrices (docs/model.md §3). DOF order is node-major: (u1, v1, u2, v2, u3, v3)
// for CST and (u1, v1, phi1, u2, v2, phi2, u3, v3, phi3) for Allman; phi is
// counter-clockwise positive (docs/model.md §2). Corners must be counter-clockwise.
// An element knows nothing of springs.
#pragma once

#include <Eigen/Dense>
#include <array>

namespace lsma {

using Corners = std::array<Eigen::Vector2d, 3>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Matrix12x9d = Eigen::Matrix<double, 12, 9>;

/// Signed area (> 0 for counter-clockwise corners).
double triangle_area(const Corners& c);

/// Constant-strain triangle: K = t A B^T D B (docs/model.md §3.1).
Matrix6d cst_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness);

/// Six-node linear-strain triangle with its mid-side nodes at the edge midpoints, node order
/// 1, 2, 3, then mid(1-2), mid(2-3), mid(3-1); DOF order (u, v) per node.
/// K12 = t * integral(B^T D B dA), integrated exactly by the 3-point mid-side rule.
Matrix12d lst_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness);

/// Allman's mid-side reconstruction (docs/model.md §3.2, paper Eq. 15): for edge a->b,
///   u_mid = (u_a + u_b)/2 + dy (phi_b - phi_a)/8,  v_mid = (v_a + v_b)/2 - dx (phi_b - phi_a)/8.
Matrix12x9d allman_transform(const Corners& c);

/// Allman's 9-DOF triangle: K9 = T^T K12 T (paper Eq. 16).
Matrix9d allman_stiffness(const Corners& c, const Eigen::Matrix3d& D, double thickness);

}  // namespace lsma
