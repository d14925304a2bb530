// The Born model (the paper's §6.2 and Fig. 1 contrast): every spring has a normal and a
// shear stiffness acting on the global displacement difference of its ends, and no angle
// spring. Its block is k_n n n^T + k_s s s^T with n the reference direction and s = z x n,
// k_n, k_s the spring-frame stiffnesses of the CST mapping. It resists shear, so it is not
// tied to one Poisson's ratio, but a rigid rotation theta moves the ends by L theta along s
// and so loads every shear spring with k_s L theta: it is not rotation invariant, not even
// for small rotations.
#pragma once

#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// A Born lattice from a lattice mapped from CST (same nodes, springs, masses).
Lattice born_lattice(const Lattice& cst);

}  // namespace lsma
