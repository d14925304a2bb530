// Reader for Gmsh's MSH format, ASCII versions 4.1 and 2.2.
#pragma once

#include <string>

#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// Reads 3-node triangles (type 2) from an ASCII MSH 4.1 or 2.2 file. Lines (type 1) and
/// points (type 15) only carry physical groups into node_groups; any other element type
/// is refused. Physical surfaces become material regions (tri_region/region_names) and
/// node groups; physical curves and points become node groups. Unnamed physical groups
/// are named by their tag ("3"). The result has been through finalize_mesh. Errors are
/// InputError with "path:line:" and what was wrong.
TriMesh read_gmsh(const std::string& path);

}  // namespace lsma
