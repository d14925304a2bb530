// The VTU files of a lattice state (VTK XML UnstructuredGrid; docs/deck.md, "Outputs"), both
// with one point per lattice point at its reference position (z = 0) and the point data
// displacement (u, v, 0) and rotation phi, so that ParaView's "Warp By Vector" on
// displacement shows either deformed:
//  - lattice_vtu: the triangles (VTK_TRIANGLE) with their strain and stress tensors and
//    damage (output/triangle_fields.hpp), and per point also the velocity (dynamic runs),
//    the damage fraction and the mass;
//  - springs_vtu: one line cell (VTK_LINE) per spring with its strains, forces and state.
// The arrays are ASCII or zlib-compressed appended binary, Float32 or Float64
// (output/vtk_xml.hpp).
#pragma once

#include <string>
#include <vector>

#include "lsma/core/vocabulary.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/output/triangle_fields.hpp"

namespace lsma {

/// What a frame of the triangles shows: the lattice's points, the state (u, v, phi) and, for
/// dynamic runs, the velocities (vu, vv, vphi; null: no velocity array).
struct LatticeFrame {
  const Lattice* lattice = nullptr;
  const FrameTriangles* triangles = nullptr;
  const double *u = nullptr, *v = nullptr, *phi = nullptr;
  const double *vu = nullptr, *vv = nullptr, *vphi = nullptr;
  bool corotated = false;                                // triangle_fields' frame
  const std::vector<double>* triangle_weight = nullptr;  // 1 - damage per triangle, or null
  /// The points' damage fraction, where the triangles do not hold all of every point's (a
  /// rank's piece of a distributed run); null: formed from the triangles.
  const double* point_damage = nullptr;
};

/// precision: the binary files' floating-point type (output/vtk_xml.hpp).
std::string lattice_vtu(const LatticeFrame& frame, VtuFormat format,
                        VtuPrecision precision = VtuPrecision::float32);

/// cells: the springs shown, in this order (null: all of lat's).
std::string springs_vtu(const Lattice& lat, const double* u, const double* v, const double* phi,
                        VtuFormat format, VtuPrecision precision = VtuPrecision::float32,
                        const std::vector<int>* cells = nullptr);

/// The .pvtu of a frame cut into pieces (VTK XML PUnstructuredGrid): the piece files, relative
/// to the .pvtu, and the declarations of their arrays read off `piece`, the text of one of them
/// (every piece of a frame has the same arrays).
std::string pvtu_index(const std::string& piece, const std::vector<std::string>& piece_files);

}  // namespace lsma
