#include "lsma/fracture/softening.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "lsma/core/error.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lsma {

namespace {

// G = F^T F - I of a triangle (symmetric: G11, G22, G12), from its nodes' displacements and
// the inverse I of its reference edge matrix. The displacement gradient H (F = I + H) and
// G = H + H^T + H^T H are formed without adding and removing the identity.
struct Green {
  double G11, G22, G12;
};
inline Green green(const std::array<int, 3>& t, const double* I, const double* u, const double* v) {
  const double du1 = u[t[1]] - u[t[0]], du2 = u[t[2]] - u[t[0]];
  const double dv1 = v[t[1]] - v[t[0]], dv2 = v[t[2]] - v[t[0]];
  const double H11 = du1 * I[0] + du2 * I[2], H12 = du1 * I[1] + du2 * I[3];
  const double H21 = dv1 * I[0] + dv2 * I[2], H22 = dv1 * I[1] + dv2 * I[3];
  return {2 * H11 + H11 * H11 + H21 * H21, 2 * H22 + H12 * H12 + H22 * H22,
          H12 + H21 + H11 * H12 + H21 * H22};
}

// g1 = lambda_1^2 - 1, the larger eigenvalue of G.
inline double largest(const Green& g) {
  const double mean = 0.5 * (g.G11 + g.G22), half = 0.5 * (g.G11 - g.G22);
  return mean + std::sqrt(half * half + g.G12 * g.G12);
}

// lambda_1 - 1 without cancelling.
inline double stretch_minus_one(double g1) { return g1 / (1.0 + std::sqrt(1.0 + g1)); }

inline RankineCoefficients rankine_coefficients(const SofteningLaw& law) {
  const double nu = law.poisson_ratio;
  return {law.plane_strain ? nu / ((1 + nu) * (1 - 2 * nu)) : nu / (1 - nu * nu), 1 / (1 + nu)};
}

// max(0, sigma_1 / E) from G = 2 E_G and its largest eigenvalue g1.
inline double rankine_strain(const Green& g, double g1, const RankineCoefficients& c) {
  return std::max(0.0, 0.5 * (c.a * (g.G11 + g.G22) + c.b * g1));
}

}  // namespace

TriangleSoftening::TriangleSoftening(const ElementBlocks& eb, const NodeArrays& nodes,
                                     const std::vector<int>& tri_region,
                                     const std::vector<SofteningLaw>& law_by_region)
    : eb_(eb), nodes_(nodes), laws_(law_by_region) {
  const int nt = eb.n_tris();
  LSMA_REQUIRE(static_cast<int>(tri_region.size()) == nt,
               "softening: one region per triangle expected");
  law_of_.assign(nt, -1);
  kappa_.assign(nt, 0.0);
  omega_.assign(nt, 0.0);
  width_.assign(nt, 0.0);
  eps_f_.assign(nt, 0.0);
  onset_.assign(nt, 0.0);
  inverse_.assign(4 * static_cast<std::size_t>(nt), 0.0);
  for (const SofteningLaw& law : laws_) {
    const RankineCoefficients c = rankine_coefficients(law);
    const bool rankine = law.measure == SofteningMeasure::rankine;
    const std::uint64_t all = rankine ? ~std::uint64_t{0} : 0;
    double lanes;
    std::memcpy(&lanes, &all, sizeof lanes);
    measure_.push_back({rankine, c, lanes});
  }
  for (int e = 0; e < nt; ++e) {
    const int r = tri_region[e];
    LSMA_REQUIRE(r >= 0 && r < static_cast<int>(laws_.size()), "softening: region without a law");
    if (!laws_[r].softens()) continue;
    const auto& t = eb.tri[e];
    const double A11 = nodes.x0[t[1]] - nodes.x0[t[0]], A12 = nodes.x0[t[2]] - nodes.x0[t[0]];
    const double A21 = nodes.y0[t[1]] - nodes.y0[t[0]], A22 = nodes.y0[t[2]] - nodes.y0[t[0]];
    const double det = A11 * A22 - A12 * A21;
    double* I = &inverse_[4 * static_cast<std::size_t>(e)];
    I[0] = A22 / det;
    I[1] = -A12 / det;
    I[2] = -A21 / det;
    I[3] = A11 / det;
    double longest = 0;
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      longest = std::max(longest, std::hypot(nodes.x0[b] - nodes.x0[a], nodes.y0[b] - nodes.y0[a]));
    }
    const double lch = laws_[r].characteristic_length();
    if (!(longest < 2 * lch)) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "material '%s': a triangle side of %.4g m reaches 2 l_ch = 2 E G_F / f_t^2 = "
                    "%.4g m; its softening would snap back (docs/fracture.md §5): refine the mesh "
                    "below %.4g m",
                    laws_[r].material.c_str(), longest, 2 * lch, 2 * lch);
      throw InputError(buf);
    }
    law_of_[e] = r;
    softening_.push_back(e);
  }
}

double TriangleSoftening::damage_of(double kappa, double eps_0, double eps_f) {
  if (!(kappa > eps_0)) return 0.0;
  if (kappa >= eps_f) return 1.0;
  return 1.0 - (eps_0 / kappa) * (eps_f - kappa) / (eps_f - eps_0);
}

double TriangleSoftening::equivalent_strain(int e, const double* u, const double* v, double* nx,
                                            double* ny) const {
  const Green g = green(eb_.tri[e], &inverse_[4 * static_cast<std::size_t>(e)], u, v);
  const double g1 = largest(g);
  const bool rankine = law_of_[e] >= 0 && law(e).measure == SofteningMeasure::rankine;
  if (nx) {
    // Eigenvector of G for g1: the better conditioned of its two forms.
    double ax = g1 - g.G22, ay = g.G12, bx = g.G12, by = g1 - g.G11;
    if (ax * ax + ay * ay < bx * bx + by * by) ax = bx, ay = by;
    const double len = std::hypot(ax, ay);
    *nx = len > 0 ? ax / len : 1.0;
    *ny = len > 0 ? ay / len : 0.0;
  }
  return rankine ? rankine_strain(g, g1, rankine_coefficients(law(e))) : stretch_minus_one(g1);
}

// eps_eq = sqrt(1 + g1) - 1 with g1 = n^T G n (n the unit eigenvector of g1), so
// d eps_eq / dt = n^T G' n / (2 (1 + eps_eq)), G' = L + L^T + L^T H + H^T L where L = H' is
// the velocity gradient (the same gather as H, with the velocities).
double TriangleSoftening::equivalent_strain_rate(int e, const double* u, const double* v,
                                                 const double* vu, const double* vv) const {
  const auto& t = eb_.tri[e];
  const double* I = &inverse_[4 * static_cast<std::size_t>(e)];
  double nx = 1, ny = 0;
  const double eq = equivalent_strain(e, u, v, &nx, &ny);
  auto gradient = [&](const double* a, const double* b, double M[4]) {
    const double da1 = a[t[1]] - a[t[0]], da2 = a[t[2]] - a[t[0]];
    const double db1 = b[t[1]] - b[t[0]], db2 = b[t[2]] - b[t[0]];
    M[0] = da1 * I[0] + da2 * I[2], M[1] = da1 * I[1] + da2 * I[3];
    M[2] = db1 * I[0] + db2 * I[2], M[3] = db1 * I[1] + db2 * I[3];
  };
  double H[4], L[4];
  gradient(u, v, H);
  gradient(vu, vv, L);
  // F' ^T F + F^T F' with F = I + H: (L^T (I + H))_ij + ((I + H)^T L)_ij.
  const double F[4] = {1 + H[0], H[1], H[2], 1 + H[3]};
  const double A11 = L[0] * F[0] + L[2] * F[2], A12 = L[0] * F[1] + L[2] * F[3];
  const double A21 = L[1] * F[0] + L[3] * F[2], A22 = L[1] * F[1] + L[3] * F[3];
  const double G11 = 2 * A11, G22 = 2 * A22, G12 = A12 + A21;
  const double along = nx * nx * G11 + 2 * nx * ny * G12 + ny * ny * G22;  // n^T G' n
  if (law(e).measure == SofteningMeasure::rankine) {
    // d/dt of (a tr G + b g1) / 2 where it is positive.
    const RankineCoefficients c = rankine_coefficients(law(e));
    return eq > 0 ? 0.5 * (c.a * (G11 + G22) + c.b * along) : 0.0;
  }
  return along / (2 * (1 + eq));
}

namespace {
// The equivalent strains of n <= 64 triangles from their G (and, for the Rankine measure, its
// coefficients), two at a time in SSE2, and which of them pass their history: bit q of the
// result is set where eps_eq > history[q]. Each lane does the scalar code's operations in its order
// (largest, stretch_minus_one, rankine_strain), so eq[q] has the bits equivalent_strain gives.
// rankine[q]: all bits set for a triangle of the Rankine measure, 0 for the principal strain.
std::uint64_t equivalent_strains(int n, const double* G11, const double* G22, const double* G12,
                                 const double* ca, const double* cb, const double* rankine,
                                 const double* history, double* eq) {
  std::uint64_t pass = 0;
  int k = 0;
#if defined(__SSE2__)
  const __m128d half = _mm_set1_pd(0.5), one = _mm_set1_pd(1.0), zero = _mm_setzero_pd();
  for (; k + 2 <= n; k += 2) {
    const __m128d a = _mm_loadu_pd(G11 + k), b = _mm_loadu_pd(G22 + k), c = _mm_loadu_pd(G12 + k);
    const __m128d trace = _mm_add_pd(a, b);
    const __m128d mean = _mm_mul_pd(half, trace);
    const __m128d h = _mm_mul_pd(half, _mm_sub_pd(a, b));
    const __m128d g = _mm_add_pd(mean, _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(h, h), _mm_mul_pd(c, c))));
    const __m128d principal = _mm_div_pd(g, _mm_add_pd(one, _mm_sqrt_pd(_mm_add_pd(one, g))));
    // std::max(0.0, x) is x where 0 < x, else 0 (also for NaN): maxpd(x, 0) alike
    const __m128d stress =
        _mm_max_pd(_mm_mul_pd(half, _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(ca + k), trace),
                                               _mm_mul_pd(_mm_loadu_pd(cb + k), g))),
                   zero);
    const __m128d r = _mm_loadu_pd(rankine + k);
    const __m128d value = _mm_or_pd(_mm_and_pd(r, stress), _mm_andnot_pd(r, principal));
    _mm_storeu_pd(eq + k, value);
    const int above = _mm_movemask_pd(_mm_cmpgt_pd(value, _mm_loadu_pd(history + k)));
    pass |= static_cast<std::uint64_t>(above) << k;
  }
#endif
  for (; k < n; ++k) {
    const Green g{G11[k], G22[k], G12[k]};
    const double g1 = largest(g);
    std::uint64_t bits;
    std::memcpy(&bits, rankine + k, sizeof bits);
    eq[k] = bits ? rankine_strain(g, g1, {ca[k], cb[k]}) : stretch_minus_one(g1);
    if (eq[k] > history[k]) pass |= std::uint64_t{1} << k;
  }
  return pass;
}

}  // namespace

// Everything a triangle's update changes (kappa, the band width at the onset, omega) depends
// on that triangle alone, so the whole update runs in the parallel pass. Thread t takes the
// t-th contiguous share of the softening triangles (increasing id) and collects the steps of
// its share in order; the shares are appended in thread order, so the list is in increasing
// id and, like every value, the same for any thread count. (A serial pass over all softening
// triangles after the strains, as before, cost as much as the strains while loading: every
// history grows then, 2e6 triangles at 1e6 nodes, docs/performance.md.)
// Each share goes in batches of 64 without a branch per triangle: the strain tensors G of a
// batch (a triangle the update leaves alone, released or fully damaged, gets an infinite
// history), then every triangle's eps_eq, two per SSE2 instruction, and its test against the
// history as one bit of a mask, then the raises of the mask's bits in order. (Filters that
// skipped the square roots of triangles surely below their history cost more than the roots:
// their bounds, the compaction of the triangles left, and branches that a vibrating body, with
// about half of its triangles on either side of their history, makes unpredictable;
// docs/performance.md, "Fourth pass".)
void TriangleSoftening::update(const double* u, const double* v,
                               const std::vector<std::uint8_t>& skip,
                               std::vector<DamageStep>& grown, const double* vu, const double* vv) {
  const long m = static_cast<long>(softening_.size());
  if (parts_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    parts_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  int teams = 1;
  long capped = 0;
#pragma omp parallel reduction(+ : capped)
  {
    const int nt = omp_get_num_threads(), t = omp_get_thread_num();
#pragma omp single
    teams = nt;
    std::vector<DamageStep>& mine = parts_[static_cast<std::size_t>(t)];
    mine.clear();
    constexpr int batch = 64;
    double G11[batch], G22[batch], G12[batch], ca[batch], cb[batch], rankine[batch];
    double history[batch], eq[batch];
    const long end = m * (t + 1) / nt;
    for (long k0 = m * t / nt; k0 < end; k0 += batch) {
      const int n = static_cast<int>(std::min<long>(end - k0, batch));
      const int* ids = &softening_[static_cast<std::size_t>(k0)];
      bool strained = false;
      for (int q = 0; q < n; ++q) {
        const int e = ids[q];
        const Green g = green(eb_.tri[e], &inverse_[4 * static_cast<std::size_t>(e)], u, v);
        G11[q] = g.G11;
        G22[q] = g.G22;
        G12[q] = g.G12;
        strained |= (g.G11 != 0.0) | (g.G22 != 0.0) | (g.G12 != 0.0);
        const Measure& measure = measure_[law_of_[e]];
        ca[q] = measure.c.a;
        cb[q] = measure.c.b;
        rankine[q] = measure.lanes;
        history[q] = omega_[e] < 1.0 && !skip[e] ? kappa_[e] : HUGE_VAL;
      }
      // A batch at rest (G = 0 exactly: eps_eq = 0 <= kappa for both measures) decides nothing.
      if (!strained) continue;
      // the plain rule: kappa = max(kappa, eps_eq), eps_eq as equivalent_strain gives it; the
      // triangles that pass, in increasing id
      for (std::uint64_t pass = equivalent_strains(n, G11, G22, G12, ca, cb, rankine, history, eq);
           pass != 0; pass &= pass - 1) {
        const int q = std::countr_zero(pass);
        raise(ids[q], eq[q], u, v, vu, vv, mine, capped);
      }
    }
  }
  capped_ += capped;
  for (int t = 0; t < teams; ++t)
    grown.insert(grown.end(), parts_[static_cast<std::size_t>(t)].begin(),
                 parts_[static_cast<std::size_t>(t)].end());
}

void TriangleSoftening::raise(int e, double eq, const double* u, const double* v, const double* vu,
                              const double* vv, std::vector<DamageStep>& mine, long& capped) {
  const SofteningLaw& law = laws_[law_of_[e]];
  const double eps_0 = law.onset_strain();
  if (width_[e] == 0.0 && eq > eps_0) {
    // The rate law's strength: the onset waits for DIF eps_0 (without a law DIF = 1).
    const double dif =
        law.rate_law == RateLaw::none || !vu
            ? 1.0
            : dynamic_increase_factor(law.rate_law, equivalent_strain_rate(e, u, v, vu, vv));
    // The band width along the crack's normal (the principal direction now).
    double nx = 1, ny = 0;
    equivalent_strain(e, u, v, &nx, &ny);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int a : eb_.tri[e]) {
      const double p = nodes_.x0[a] * nx + nodes_.y0[a] * ny;
      lo = std::min(lo, p);
      hi = std::max(hi, p);
    }
    const double width = hi - lo;
    double factor = dif;
    bool cap = false;
    if (dif > 1.0) {
      // eps_f > DIF eps_0 needs DIF^2 < 2 l_ch / w_e: above, a brittle drop.
      const double most = std::sqrt(2.0 * law.characteristic_length() / width);
      if (factor > most) factor = most, cap = true;
    }
    if (eq > factor * eps_0) {
      // Onset: the band width and the strength, fixed from now on.
      width_[e] = width;
      onset_[e] = factor == 1.0 ? eps_0 : factor * eps_0;
      eps_f_[e] =
          std::max(onset_[e], 2.0 * law.fracture_energy / (factor * law.tensile_strength * width));
      if (cap) ++capped;
    }
  }
  kappa_[e] = eq;
  if (width_[e] == 0.0) return;  // below the onset
  const double w = damage_of(eq, onset_[e], eps_f_[e]);
  if (w > omega_[e]) {
    mine.push_back({e, omega_[e], w});
    omega_[e] = w;
  }
}

void TriangleSoftening::set_state(int e, const TriangleSofteningState& s) {
  LSMA_REQUIRE(law_of_[e] >= 0 && s.omega >= omega_[e],
               "softening: a state set on a triangle that does not soften, or with less damage");
  kappa_[e] = s.kappa;
  omega_[e] = s.omega;
  width_[e] = s.width;
  eps_f_[e] = s.eps_f;
  onset_[e] = s.onset;
}

void TriangleSoftening::save_state(StateWriter& out) const {
  out.put("softening.kappa", kappa_);
  out.put("softening.omega", omega_);
  out.put("softening.width", width_);
  out.put("softening.eps_f", eps_f_);
  out.put("softening.onset", onset_);
  out.put("softening.capped", capped_);
}

void TriangleSoftening::restore_state(const StateReader& in) {
  in.get("softening.kappa", kappa_, static_cast<long>(kappa_.size()));
  in.get("softening.omega", omega_, static_cast<long>(omega_.size()));
  in.get("softening.width", width_, static_cast<long>(width_.size()));
  in.get("softening.eps_f", eps_f_, static_cast<long>(eps_f_.size()));
  in.get("softening.onset", onset_, static_cast<long>(onset_.size()));
  capped_ = in.get_long("softening.capped");
}

}  // namespace lsma
