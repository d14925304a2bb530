// Per-spring critical tensile strains (docs/model.md §6): the material's eps_t, optionally scaled
// by a Weibull-distributed factor of mean 1 for heterogeneous materials, with the springs
// that never break (materials without eps_t, and bonded material interfaces) marked.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// Marks a spring that never breaks.
inline constexpr double unbreakable = std::numeric_limits<double>::infinity();

struct StrengthOptions {
  /// eps_t per mesh region (index = region id); <= 0 or infinite: the region's springs
  /// never break. A spring belongs to the lowest region of its triangles (SpringArrays::region).
  std::vector<double> critical_strain_by_region;
  /// Springs on an interface between two regions never break (the paper's bonded
  /// interface between concrete and the steel plates).
  bool bonded_interfaces = true;
  /// Weibull modulus m of the strength factor; 0 = every spring of a region has eps_t.
  double weibull_modulus = 0;
  std::uint64_t weibull_seed = 1;
};

/// eps_t of every spring (unbreakable where it never breaks). The Weibull factor of spring
/// s is  w = lambda (-ln(1 - U_s))^(1/m)  with lambda = 1 / Gamma(1 + 1/m), so that E[w] = 1,
/// and U_s a uniform number from a counter-based generator keyed by (seed, s): the field
/// depends on the seed and the spring's id only, not on the thread count or the call order.
/// Throws InputError for a region without an entry or a negative modulus.
std::vector<double> spring_critical_strains(const Lattice& lat, const StrengthOptions& options);

/// The uniform number in [0, 1) of spring s (splitmix64 of seed and s, 53 bits).
double strength_uniform(std::uint64_t seed, std::uint64_t s);

}  // namespace lsma
