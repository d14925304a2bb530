// The triangles' own stiffness blocks, kept beside the springs where a solver needs them:
// fracture releases a broken spring's triangles by subtracting their blocks
// (fracture/fracture.hpp), and the element co-rotated forces turn each triangle's blocks by
// its own rotation (forces/element_corotated_forces.hpp). A spring's block is the sum of its
// triangles' blocks, S_ij = -(K^e1_ij + K^e2_ij) (paper Eq. 20). Prepared by mapping/
// (element_blocks.hpp); plain data, no knowledge of the element that produced them.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace lsma {

struct ElementBlocks {
  std::vector<std::array<int, 3>> tri;  // corners, counter-clockwise, length n_tri
  // 6 blocks of 9 per triangle, row-major: S^e_ab = -K^e_ab for the ordered corner pairs
  // (a, b) = (0,1), (0,2), (1,0), (1,2), (2,0), (2,1); length 54 n_tri.
  std::vector<double> block;
  std::vector<std::array<int, 3>> spring;  // lattice spring of edge (0,1), (1,2), (2,0)
  std::vector<std::uint8_t> broken;        // 3 per triangle: 1 = the edge's spring is broken
  bool phi_offsets = false;                // node-frame lattices (opt): add (phi_a - omega_e)
                                           // (Y_ab, -X_ab) to D_ab

  int n_tris() const { return static_cast<int>(tri.size()); }
  bool empty() const { return tri.empty(); }
};

}  // namespace lsma
