// Boundary of a triangle mesh: the edges that belong to exactly one triangle.
#pragma once

#include <array>
#include <vector>

#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// Boundary edges as (a, b) in the counter-clockwise order of their triangle, so that the
/// outward normal is (dy, -dx)/len. Sorted by (min, max) node id.
std::vector<std::array<int, 2>> boundary_edges(const TriMesh& mesh);

}  // namespace lsma
