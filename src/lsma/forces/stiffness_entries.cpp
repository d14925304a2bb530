#include "lsma/forces/stiffness_entries.hpp"

namespace lsma {

Eigen::SparseMatrix<double> assemble_lattice_stiffness(const Lattice& lat) {
  const int nd = lat.dofs_per_node;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * static_cast<std::size_t>(lat.n_springs()));
  for_each_stiffness_entry(lat, nd, [&](int a, int p, int b, int q, double k) {
    trip.emplace_back(nd * a + p, nd * b + q, k);
  });
  Eigen::SparseMatrix<double> K(nd * lat.n_nodes(), nd * lat.n_nodes());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

}  // namespace lsma
