// The triangles' own blocks of a mapped lattice (lattice/element_blocks.hpp), for fracture
// and the element co-rotated forces: S^e_ab = -K^e_ab of each triangle, with its edges'
// springs. Kept apart from map_fe_to_springs because they cost 54 values per triangle
// (about twice the springs' blocks) and most runs do not need them.
#pragma once

#include "lsma/fem/fe_assembly.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// The triangles' blocks of `lat`, the lattice mapped from (mesh, fe) (springs sorted by
/// (i, j) as map_fe_to_springs makes them), with the broken flags of its springs' states.
/// The Born model is refused (InputError): its springs are not sums of triangle blocks.
ElementBlocks element_blocks(const TriMesh& mesh, const FeModel& fe, const Lattice& lat);

/// Stores element_blocks(mesh, fe, lat) in lat.elements.
void add_element_blocks(const TriMesh& mesh, const FeModel& fe, Lattice& lat);

}  // namespace lsma
