// The triangles of a problem as its VTU frames show them (output/triangle_fields.hpp): the
// mesh's triangles and each region's plane elasticity, read off the FE model's materials once
// per run, so that the writer needs no element (docs/architecture.md).
#pragma once

#include "lsma/output/triangle_fields.hpp"
#include "lsma/run/problem.hpp"

namespace lsma {

FrameTriangles frame_triangles(const Problem& p);

}  // namespace lsma
