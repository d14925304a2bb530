#include "lsma/dynamics/ledger_sums.hpp"

#include "lsma/core/deterministic_sum.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/fracture/fracture.hpp"

namespace lsma {

std::array<std::int64_t, LedgerSums::words> LedgerSums::pack() {
  std::array<std::int64_t, words> w{};
  for (int t = 0; t < terms; ++t) {
    const auto& digits = sum[t].normalized();
    std::copy(digits.begin(), digits.end(), w.begin() + t * ExactSum::words);
  }
  return w;
}

LedgerSums LedgerSums::unpack(const std::int64_t* w) {
  LedgerSums s;
  for (int t = 0; t < terms; ++t) s.sum[t] = ExactSum::from_words(w + t * ExactSum::words);
  return s;
}

void add_ledger_terms(LedgerSums& sums, const Lattice& lat, bool triangle_energy,
                      const Fracture* fracture, const std::array<const double*, 3>& x,
                      const std::array<const double*, 3>& vel,
                      const std::array<const double*, 3>& f, const double* damping,
                      const LedgerShare& share) {
  const int n = share.points ? static_cast<int>(share.points->size()) : lat.n_nodes();
  auto point = [&](int k) { return share.points ? (*share.points)[k] : k; };
  const bool rot = lat.dofs_per_node == 3;
  const double* m = lat.nodes.mass.data();
  const double* J = lat.nodes.inertia.data();
  auto over_points = [&](auto term) {
    return deterministic_chunked_exact_sum(n, [&](int first, int last, ExactSum& s) {
      for (int k = first; k < last; ++k) s.add(term(point(k)));
    });
  };
  if (share.kinetic) {
    sums.sum[LedgerSums::kinetic_translational] +=
        over_points([&](int a) { return m[a] * (vel[0][a] * vel[0][a] + vel[1][a] * vel[1][a]); });
    if (rot)
      sums.sum[LedgerSums::kinetic_rotational] +=
          over_points([&](int a) { return J[a] * vel[2][a] * vel[2][a]; });
  }
  if (damping) sums.sum[LedgerSums::damping] += over_points([&](int a) { return damping[a]; });
  if (triangle_energy) {
    const double* weight = fracture ? fracture->triangle_weights().data() : nullptr;
    sums.sum[LedgerSums::elastic] += element_corotated_energy_sum(
        lat.elements, lat.nodes, x[0], x[1], x[2], weight, share.triangles);
  } else {
    sums.sum[LedgerSums::elastic] += over_points([&](int a) {
      double s = f[0][a] * x[0][a] + f[1][a] * x[1][a];
      if (rot) s += f[2][a] * x[2][a];
      return s;
    });
  }
  if (fracture)
    fracture->contact().add_ledger_terms(lat, x[0], x[1], share.contacts,
                                         sums.sum[LedgerSums::contact_energy],
                                         sums.sum[LedgerSums::contact_work]);
}

LedgerEnergies ledger_energies(const LedgerSums& sums, bool triangle_energy) {
  LedgerEnergies e;
  e.kinetic_translational = 0.5 * sums.sum[LedgerSums::kinetic_translational].value();
  e.kinetic_rotational = 0.5 * sums.sum[LedgerSums::kinetic_rotational].value();
  e.damping = sums.sum[LedgerSums::damping].value();
  const double elastic = sums.sum[LedgerSums::elastic].value();
  const double psi = sums.sum[LedgerSums::contact_energy].value();
  // Linear springs: U = 1/2 d^T K d = -1/2 f_int . d, with the contact forces in f_int taken
  // back out and the contacts' own energy added. Objective forces: the co-rotated intact
  // triangles' energy plus the contacts'.
  e.elastic = triangle_energy
                  ? elastic + psi
                  : -0.5 * elastic + (0.5 * sums.sum[LedgerSums::contact_work].value() + psi);
  return e;
}

}  // namespace lsma
