// Which element the lattice is mapped from. "lsma" is the paper's model (Allman's 9-DOF
// triangle, springs with normal, shear and angle stiffness); "cst" is the paper's baseline
// "without angle spring" (constant-strain triangle, no phi); "born" keeps only the normal
// and shear stiffness of the cst springs, on global displacement differences (the Born
// model of the paper's §6.2 and Fig. 1: not rotation invariant, not the FE model); "opt" is
// Felippa's optimal ANDES triangle with drilling freedoms (same nine DOFs as Allman's, but its
// uniform-phi mode carries energy: docs/opt.md).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "lsma/core/vocabulary.hpp"
#include "lsma/fem/elements.hpp"

namespace lsma {

// ElementModel, its names and has_rotation are in core/vocabulary.hpp.

/// Active DOFs per node in the FE model: 3 (u, v, phi) for lsma and opt, 2 (u, v) for cst and born.
int dofs_per_node(ElementModel m);
/// Whether the element's uniform-phi mode (u = v = 0, phi = c) carries energy (opt). Then the
/// block rows of K do not sum to zero (paper Eq. 19 fails), and the springs reproduce K d only
/// if each end measures the relative displacement in a frame turned by its phi (docs/model.md §8,
/// docs/opt.md): the lattice's linear forces take that form for such a model.
inline bool uniform_phi_carries_energy(ElementModel m) { return m == ElementModel::opt; }

/// The corner moments of the consistent load of a uniform edge traction, as a multiple of
/// Allman's: for an edge a->b with total force F and edge vector e, M_b = -M_a =
/// factor (F_x e_y - F_y e_x) / 12. 1 for Allman's quadratic normal edge displacement (lsma),
/// alpha_b = 3/2 for OPT's lumped drilling moments (fem/andes_triangle.hpp), 0 without phi.
double consistent_edge_moment_factor(ElementModel m);

/// Element stiffness in the lattice's uniform layout of 3 DOFs per node (u, v, phi);
/// for cst (and born, which is read off it) the phi rows and columns are zero. lsma: Allman's
/// triangle; opt: Felippa's OPT (fem/andes_triangle.hpp).
Matrix9d element_stiffness_3dof(ElementModel m, const Corners& c, const Eigen::Matrix3d& D,
                                double thickness);

}  // namespace lsma
