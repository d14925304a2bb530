// Selecting nodes geometrically. Named mesh groups live in TriMesh::node_groups.
#pragma once

#include <vector>

#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// Relative tolerance of geometric selections, times the mesh's bounding-box diagonal.
inline constexpr double node_set_tolerance = 1e-9;

/// Nodes with xmin <= x <= xmax and ymin <= y <= ymax (widened by the tolerance), sorted.
std::vector<int> nodes_in_box(const TriMesh& mesh, double xmin, double ymin, double xmax,
                              double ymax);

/// The node nearest to (x, y); ties go to the lowest id.
int nearest_node(const TriMesh& mesh, double x, double y);

/// Bounding-box diagonal of the mesh [m].
double mesh_diameter(const TriMesh& mesh);

}  // namespace lsma
