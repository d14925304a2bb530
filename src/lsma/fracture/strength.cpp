#include "lsma/fracture/strength.hpp"

#include <cmath>
#include <string>

#include "lsma/core/error.hpp"

namespace lsma {

double strength_uniform(std::uint64_t seed, std::uint64_t s) {
  // splitmix64 (Steele, Lea, Flood 2014) of a key mixing seed and spring id.
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + (s + 1) * 0xD1B54A32D192ED03ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::vector<double> spring_critical_strains(const Lattice& lat, const StrengthOptions& options) {
  LSMA_REQUIRE(options.weibull_modulus >= 0,
               "fracture: weibull_modulus must be >= 0 (0 = uniform strength)");
  const int m = lat.n_springs();
  const double wm = options.weibull_modulus;
  const double lambda = wm > 0 ? 1.0 / std::tgamma(1.0 + 1.0 / wm) : 1.0;
  std::vector<double> eps(static_cast<std::size_t>(m), unbreakable);
  for (int s = 0; s < m; ++s) {
    const int r = lat.springs.region[s];
    LSMA_REQUIRE(r >= 0 && r < static_cast<int>(options.critical_strain_by_region.size()),
                 "fracture: no critical strain given for region " + std::to_string(r));
    const double e = options.critical_strain_by_region[r];
    if (!(e > 0) || std::isinf(e)) continue;
    if (options.bonded_interfaces && lat.springs.on_interface[s]) continue;
    double w = 1.0;
    if (wm > 0)
      w = lambda * std::pow(-std::log1p(-strength_uniform(options.weibull_seed, s)), 1.0 / wm);
    eps[s] = e * w;
  }
  return eps;
}

}  // namespace lsma
