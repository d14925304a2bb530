// Strain softening of triangles, regularised by the crack band (Bažant & Oh 1983;
// docs/fracture.md §5). The brittle law of the paper breaks a spring at eps_t and releases
// 1/2 kappa E eps_t^2 h per unit crack area: an energy that falls with the spacing h. Here a
// material with a tensile strength f_t and a fracture energy G_F damages its triangles
// instead: triangle e keeps (1 - omega_e) of its stiffness, K = sum_e (1 - omega_e) K_e, so
// the lattice stays the assembly of (damaged) triangles -- symmetric, conservative, with
// forces that balance triangle by triangle.
//
// The law, per triangle, in uniaxial terms (stress sigma, strain eps, E the material's):
//   eps_eq  = lambda_1 - 1, the largest principal stretch of the triangle's deformation
//             gradient minus 1 (objective, no rotation needed: lambda_1^2 is the largest
//             eigenvalue of F^T F);
//   kappa   = the largest eps_eq so far (irreversible: unloading follows the secant);
//   eps_0   = f_t / E, onset;  eps_f = 2 G_F / (f_t w_e), full damage;
//   omega   = 1 - (eps_0 / kappa) (eps_f - kappa) / (eps_f - eps_0)  for eps_0 < kappa < eps_f,
//             0 below, 1 above:  sigma = (1 - omega) E kappa falls linearly from f_t to 0.
// The dissipation per unit volume is 1/2 f_t eps_f = G_F / w_e, so a band of triangles of
// width w_e crossed by a crack dissipates G_F per unit crack area whatever the spacing. w_e
// is the triangle's extent along the principal direction n at the onset (the crack's
// normal): for a straight crack at a random offset, the triangles it crosses have an
// expected sum of A_e / w_e of exactly the crack length (each triangle is crossed with
// probability w_e / H across a domain of extent H), docs/fracture.md §5.
// Limit: eps_f > eps_0 needs w_e < 2 l_ch, l_ch = E G_F / f_t^2; a larger triangle would
// snap back within itself. The constructor refuses such a mesh (InputError).
// The Rankine measure (measure = rankine): eps_eq = max(0, sigma_1) / E, sigma_1 the largest
// principal value of the effective stress D E_G (E_G = (F^T F - I) / 2, D the undamaged plane
// stress or strain elasticity): eps_eq = max(0, a tr E_G + b e_1), e_1 the largest principal
// value of E_G, b = 1 / (1 + nu), a = nu / (1 - nu^2) in plane stress and
// nu / ((1 + nu)(1 - 2 nu)) in plane strain. Both measures are eps_x in uniaxial stress; the
// Rankine one is the strength criterion of a brittle solid under any stress state (a triangle
// with sigma_2 = -3 sigma_1, the centre of a split disc, starts to soften at sigma_1 = f_t, where
// the principal strain reaches eps_0 already at f_t / (1 + 3 nu)), and nothing softens in
// uniaxial compression. In uniaxial strain a band dissipates (1 - nu^2) G_F / w_e with it, where
// the principal strain gives G_F / ((1 - nu^2) w_e) (docs/fracture.md §5).
// Rate dependence (optional, fracture/dynamic_increase.hpp): with a rate law the onset is
// eps_eq > DIF(eps_dot_eq) eps_0, eps_dot_eq = d eps_eq / dt from the nodes' velocities, and
// the factor is frozen at the onset: f_t -> DIF f_t, eps_f = 2 G_F / (DIF f_t w_e), so the
// triangle still dissipates G_F / w_e. DIF is capped at sqrt(2 l_ch / w_e), where eps_f
// would fall to the onset strain (a brittle drop that dissipates exactly G_F / w_e).
#pragma once

#include <string>
#include <vector>

#include "lsma/core/state_archive.hpp"
#include "lsma/fracture/dynamic_increase.hpp"
#include "lsma/lattice/element_blocks.hpp"
#include "lsma/lattice/lattice.hpp"

namespace lsma {

/// The softening law of one material; f_t = 0: the material does not soften.
struct SofteningLaw {
  std::string material;              // its name, for messages
  double youngs_modulus = 0;         // E [Pa]
  double tensile_strength = 0;       // f_t [Pa]
  double fracture_energy = 0;        // G_F [J/m^2]
  RateLaw rate_law = RateLaw::none;  // the strength's dynamic increase (none: static)
  SofteningMeasure measure = SofteningMeasure::principal_strain;  // eps_eq (see the top)
  double poisson_ratio = 0;  // nu, and the plane state: the Rankine measure's effective stress
  bool plane_strain = false;
  bool softens() const { return tensile_strength > 0 && fracture_energy > 0; }
  double onset_strain() const { return tensile_strength / youngs_modulus; }
  /// l_ch = E G_F / f_t^2 [m].
  double characteristic_length() const {
    return youngs_modulus * fracture_energy / (tensile_strength * tensile_strength);
  }
};

/// The Rankine measure's coefficients (a, b) of a law: sigma_1 / E = a tr E_G + b e_1 (see the
/// top).
struct RankineCoefficients {
  double a, b;
};

/// One triangle's damage growing in an update: omega from `before` to `after`.
struct DamageStep {
  int triangle;
  double before, after;
};

/// What the softening holds of one triangle: history, damage, band width, failure strain and
/// onset strain (0 before the onset).
struct TriangleSofteningState {
  double kappa = 0, omega = 0, width = 0, eps_f = 0, onset = 0;
};

class TriangleSoftening {
 public:
  /// law_by_region: one per mesh region (index = region id); tri_region: per triangle of eb.
  /// Throws InputError if a softening triangle's longest side reaches 2 l_ch.
  TriangleSoftening(const ElementBlocks& eb, const NodeArrays& nodes,
                    const std::vector<int>& tri_region,
                    const std::vector<SofteningLaw>& law_by_region);

  bool any() const { return !softening_.empty(); }
  /// Raises kappa and omega of every softening triangle whose equivalent strain at (u, v)
  /// passes its history; appends one step per triangle whose damage grew, in increasing id.
  /// Triangles with skip[e] set (released) are left alone. The strains are evaluated in
  /// parallel, each triangle on its own; the outcome does not depend on the thread count.
  /// (vu, vv): the nodes' velocities, read for the strain rate of triangles with a rate law
  /// (null: rate 0, the static strength).
  void update(const double* u, const double* v, const std::vector<std::uint8_t>& skip,
              std::vector<DamageStep>& grown, const double* vu = nullptr,
              const double* vv = nullptr);

  double damage(int e) const { return omega_[e]; }
  TriangleSofteningState state(int e) const {
    return {kappa_[e], omega_[e], width_[e], eps_f_[e], onset_[e]};
  }
  /// Sets triangle e's state to one that another TriangleSoftening of the same triangle reached
  /// (a distributed run's shadow takes the damage steps of the ranks that decide them). Damage
  /// only grows: InternalError if s.omega is below the triangle's damage.
  void set_state(int e, const TriangleSofteningState& s);
  double history(int e) const { return kappa_[e]; }
  /// w_e [m]: the triangle's extent along the principal direction at the onset (0 before).
  double band_width(int e) const { return width_[e]; }
  /// The dynamic increase factor frozen at the onset (1 without a rate law or before it).
  double strength_factor(int e) const {
    return width_[e] > 0 ? onset_[e] / law(e).onset_strain() : 1.0;
  }
  /// d eps_eq / dt of triangle e at (u, v) moving with velocities (vu, vv) [1/s].
  double equivalent_strain_rate(int e, const double* u, const double* v, const double* vu,
                                const double* vv) const;
  /// Softening triangles whose dynamic increase was capped at sqrt(2 l_ch / w_e).
  long capped() const { return capped_; }
  /// The triangles' history, damage, band widths, failure strains and onsets as a
  /// checkpoint holds them (records "softening.*").
  void save_state(StateWriter& out) const;
  void restore_state(const StateReader& in);
  /// The law's omega(kappa) for onset eps_0 and full damage eps_f.
  static double damage_of(double kappa, double eps_0, double eps_f);
  /// The equivalent strain lambda_1 - 1 of triangle e at (u, v), with the principal direction
  /// (nx, ny) of the stretch in the reference frame.
  double equivalent_strain(int e, const double* u, const double* v, double* nx = nullptr,
                           double* ny = nullptr) const;
  const SofteningLaw& law(int e) const { return laws_[law_of_[e]]; }

 private:
  // What the update's strain needs of a law: its measure and the Rankine coefficients.
  struct Measure {
    bool rankine;
    RankineCoefficients c;
    double lanes;  // the update's select mask: all bits set for rankine, 0 for the principal strain
  };
  // The onset, band width and damage of triangle e at the equivalent strain eq > kappa_e.
  void raise(int e, double eq, const double* u, const double* v, const double* vu, const double* vv,
             std::vector<DamageStep>& mine, long& capped);
  const ElementBlocks& eb_;
  const NodeArrays& nodes_;
  std::vector<SofteningLaw> laws_;
  std::vector<Measure> measure_;  // per law
  std::vector<int> law_of_;       // per triangle, index into laws_ (-1: no softening)
  std::vector<int> softening_;    // the softening triangles, increasing id
  std::vector<double> kappa_, omega_, width_, eps_f_;
  std::vector<double> onset_;  // per triangle: the onset strain DIF eps_0, fixed at the onset
  long capped_ = 0;
  std::vector<std::vector<DamageStep>> parts_;  // scratch of update(): per thread, its steps
  std::vector<double> inverse_;  // per triangle, 4: [X1 - X0, X2 - X0]^-1 (row-major)
};

}  // namespace lsma
