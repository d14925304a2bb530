// Gusev's mapping (docs/model.md §4, Eqs. 17-20): the assembled FE stiffness of a mesh becomes
// one spring per mesh edge carrying the off-diagonal block S_ab = -K_ab. Also lumps the mass
// (docs/model.md §5). A spring does not know where its stiffness came from afterwards.
#pragma once

#include "lsma/fem/fe_assembly.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct MappingResult {
  Lattice lattice;
  // max over nodes of |sum_b K_ab| / |K_aa| (Frobenius), the check of Eq. 19: round-off
  // for any element whose null space holds uniform translations and uniform phi.
  double max_block_row_sum = 0.0;
  // max over nodes of |K_aa - sum_b S_ab (I - r_ab e_phi^T)| / |K_aa|, r_ab = (Y_ab, -X_ab, 0):
  // the identity that K's null space (translations, the rigid rotation with phi = theta)
  // gives any element, opt included; it is what the node-frame form rests on
  // (forces/reference_forces.hpp).
  double max_diagonal_identity = 0.0;
};

/// Assembles the element blocks edge by edge and maps them to springs. Springs are ordered
/// by (i, j), i < j; nodes keep the mesh numbering.
MappingResult map_fe_to_springs(const TriMesh& mesh, const FeModel& fe);

}  // namespace lsma
