// Built-in structured rectangle: nx x ny cells, each split into triangles by a diagonal
// pattern. The mesh carries node groups "left", "right", "bottom" and "top" (its sides).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "lsma/core/vocabulary.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

/// one_way: every cell cut from lower-left to upper-right.
/// alternating: the cut flips from cell to cell, checkerboard-wise ("union jack" pairs).
/// crossed: both diagonals, with a node at each cell centre (4 triangles per cell).
/// (DiagonalPattern and its names are in core/vocabulary.hpp.)

struct RectangleSpec {
  double x0 = 0.0, y0 = 0.0;  // lower-left corner [m]
  double lx = 1.0, ly = 1.0;  // side lengths [m]
  int nx = 1, ny = 1;         // cells along x and y (lattice points: nx+1, ny+1)
  DiagonalPattern diagonal = DiagonalPattern::alternating;
};

/// Node (i, j) of the grid has id j*(nx+1) + i; centre nodes of a crossed mesh follow.
TriMesh rectangle_mesh(const RectangleSpec& spec);

}  // namespace lsma
