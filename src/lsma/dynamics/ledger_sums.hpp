// The energy ledger's kinetic, elastic and damping terms (docs/fracture.md §3) as exact sums
// (core/exact_sum.hpp) over a share of the lattice. One process adds every point, triangle
// and contact; a distributed run's rank adds the points it owns and the triangles and contacts
// it decides, and the ranks' sums are reduced (their words, one MPI_Allreduce) before
// ledger_energies() rounds them. Both add the same terms and round the same totals in the
// same formula, so the distributed ledger has one process's bits (docs/parallel.md, "Global
// sums").
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "lsma/core/exact_sum.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

class Fracture;  // fracture/fracture.hpp

/// What a share adds (null: everything): its points (kinetic and -1/2 f . d terms), its
/// triangles (co-rotated energies), and per spring whether its contact counts; `kinetic`
/// false leaves the kinetic terms out (and the velocities unread).
struct LedgerShare {
  const std::vector<int>* points = nullptr;
  const std::vector<int>* triangles = nullptr;
  const std::vector<std::uint8_t>* contacts = nullptr;
  bool kinetic = true;
};

struct LedgerSums {
  enum Term {
    kinetic_translational,  // sum m (u'^2 + v'^2)
    kinetic_rotational,     // sum J phi'^2
    elastic,                // sum of triangle energies, or sum f_int . d (linear springs)
    contact_energy,         // sum psi_s of the broken springs' contacts
    contact_work,           // sum f_c . d of their last forces
    damping,                // sum of the points' damping dissipation
    terms
  };
  std::array<ExactSum, terms> sum;
  static constexpr int words = terms * ExactSum::words;
  /// The words MPI reduces (MPI_INT64_T, MPI_SUM), and the sums of a reduced array.
  std::array<std::int64_t, words> pack();
  static LedgerSums unpack(const std::int64_t* w);
};

/// Adds the share's terms of lattice `lat` at positions x = (u, v, phi), velocities vel and
/// internal forces f (f_int, contact forces included). With `triangle_energy` (objective
/// forces, ExplicitDynamics::triangle_energy()) the elastic terms are the co-rotated
/// triangles' energies at the fracture's weights, else the linear springs' f_int . d, whose
/// contact part contact_work takes back out. fracture may be null. `damping`: the points'
/// damping dissipation (ExplicitDynamics::damping_dissipated), null without damping.
void add_ledger_terms(LedgerSums& sums, const Lattice& lat, bool triangle_energy,
                      const Fracture* fracture, const std::array<const double*, 3>& x,
                      const std::array<const double*, 3>& vel,
                      const std::array<const double*, 3>& f, const double* damping,
                      const LedgerShare& share = {});

struct LedgerEnergies {
  double kinetic_translational = 0, kinetic_rotational = 0, elastic = 0, damping = 0;
};
/// The ledger's energies of the summed terms: 1/2 sum m v^2, 1/2 sum J w^2, and the elastic
/// energy (the triangles' plus the contacts', or -1/2 f . d less the contacts' -1/2 f_c . d
/// plus their energy), and the damping dissipation.
LedgerEnergies ledger_energies(const LedgerSums& sums, bool triangle_energy);

}  // namespace lsma
