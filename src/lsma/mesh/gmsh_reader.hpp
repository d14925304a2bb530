// Reader for Gmsh's MSH format, ASCII versions 4.1 and 2.2.
#pragma once

#include <string>

#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// Reads 3-node triangles (type 2) from an ASCII MSH 4.1 or 2.2 file. Lines (type 1) and
/// points (type 15) only carry physical groups into node_groups; any other element type
/// is refused. Physical surfaces become material regions (tri_region/region_names, in tag
/// order; triangles in no physical surface get a region "" after them) and node groups;
/// physical curves and points become node groups. Unnamed physical groups are named by
/// their tag ("3"); groups and regions with no element in the file are left out.
///
/// Only the nodes that some triangle uses are kept, renumbered 0..n-1 in file order; the
/// others are dropped. Gmsh writes such nodes for construction points, e.g. the centre
/// point of a Circle (with a point element on it when nothing is physical, or with
/// Mesh.SaveAll=1), so normal output of circles is accepted. A node that a physical point
/// or curve puts into a node group must however lie on a triangle.
///
/// Refused besides: binary files and other versions; a triangle in two physical surfaces
/// (or given twice); node tags used but not defined or defined twice; a mesh not in a
/// plane z = const; two physical groups giving the same name; a truncated file. The
/// result has been through finalize_mesh, whose messages give 1-based node and triangle
/// numbers in the reader's order (triangles in file order) plus coordinates. Errors are
/// InputError with "path:line:" and what was wrong ("path:" when no line applies).
TriMesh read_gmsh(const std::string& path);

}  // namespace lsma
