// VTK XML UnstructuredGrid (.vtu, ASCII) of the lattice: one point per lattice point with
// displacement (u, v, 0) and rotation phi, one line cell per spring with its strains,
// forces and state. ParaView opens it; "Warp By Vector" on displacement shows the shape.
#pragma once

#include <string>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

std::string lattice_vtu(const Lattice& lat, const double* u, const double* v, const double* phi);

}  // namespace lsma
