// Validation shared by every mesh source (structured generator, Gmsh reader).
#pragma once

#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// Checks a freshly built mesh and brings it to the form the rest of lsma assumes.
/// Reorients clockwise triangles to counter-clockwise. Throws InputError (message starting
/// with mesh.source) for: no triangles; a corner id out of range or repeated in a triangle;
/// a zero-area triangle (|area| <= 1e-12 * h^2, h the bounding-box diagonal); two nodes at
/// the same position (within 1e-10 h); a node no triangle uses; an edge shared by more than
/// two triangles; a fold (two triangles on the same side of their shared edge). Messages
/// give 1-based triangle and node numbers (positions in mesh.tri, mesh.x) and coordinates.
/// If tri_region is empty, every triangle goes to a single region "". O(n log n).
void finalize_mesh(TriMesh& mesh);

}  // namespace lsma
