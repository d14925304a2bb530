// Softening triangles (fracture/softening.hpp): the linear crack-band law against its closed
// form, the dissipated energy against G_F / w_e per unit volume, secant unloading, and the
// stiffness left in the springs against an independent FE assembly of the damaged triangles.
#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <cmath>
#include <vector>

#include "../support/scenes.hpp"
#include "lsma/fem/fe_assembly.hpp"
#include "lsma/forces/element_corotated_forces.hpp"
#include "lsma/forces/linear_kernel.hpp"
#include "lsma/fracture/fracture.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/mapping/element_blocks.hpp"
#include "lsma/output/vtu_writer.hpp"
#include "lsma/run/dynamic_run.hpp"

namespace lsma {
namespace {

constexpr double E = 30e9, nu = 0.2, f_t = 3e6, G_F = 100.0, thickness = 0.05;

TEST(SofteningLaw, DamageIsTheLinearSofteningOfTheStressStrainCurve) {
  const double e0 = f_t / E, ef = 40 * e0;
  EXPECT_EQ(TriangleSoftening::damage_of(0.5 * e0, e0, ef), 0.0);
  EXPECT_EQ(TriangleSoftening::damage_of(e0, e0, ef), 0.0);
  EXPECT_EQ(TriangleSoftening::damage_of(ef, e0, ef), 1.0);
  for (double k : {1.5, 5.0, 20.0, 39.0}) {
    // sigma = (1 - omega) E kappa falls linearly from f_t at e0 to 0 at ef.
    const double kappa = k * e0;
    const double sigma = (1 - TriangleSoftening::damage_of(kappa, e0, ef)) * E * kappa;
    EXPECT_NEAR(sigma, f_t * (ef - kappa) / (ef - e0), 1e-9 * f_t) << k;
  }
}

struct Plate {
  Problem p;
  std::vector<double> u, v, phi;
};

// A 2 x 1 cell plate of softening concrete, lsma, plane stress; its triangles' blocks added.
Plate softening_plate(double h) {
  test::PlateSpec s;
  s.model = ElementModel::lsma;
  s.thickness = thickness;
  s.material = test::concrete();
  s.material.E = E;
  s.material.nu = nu;
  s.lx = 2 * h;
  s.ly = h;
  s.nx = 2;
  s.ny = 1;
  Plate out{test::plate(s), {}, {}, {}};
  add_element_blocks(out.p.mesh, out.p.fe, out.p.lattice);
  const int n = out.p.lattice.n_nodes();
  out.u.assign(n, 0.0);
  out.v.assign(n, 0.0);
  out.phi.assign(n, 0.0);
  return out;
}

FractureOptions softening_options() {
  FractureOptions fo;
  fo.strength.critical_strain_by_region = {0.0};  // no brittle springs
  fo.softening_by_region = {{"concrete", E, f_t, G_F}};
  return fo;
}

// Uniaxial stress along x at strain eps: u = eps x, v = -nu eps y (every triangle alike).
void stretch(Plate& pl, double eps) {
  const auto& nd = pl.p.lattice.nodes;
  for (int a = 0; a < nd.size(); ++a) {
    pl.u[a] = eps * nd.x0[a];
    pl.v[a] = -nu * eps * nd.y0[a];
  }
}

TEST(SofteningTriangles, UniaxialPullToFullDamageDissipatesGfOverTheBandWidthPerVolume) {
  const double h = 0.01;
  Plate pl = softening_plate(h);
  Lattice& lat = pl.p.lattice;
  Fracture fr(lat, pl.p.mesh, softening_options());
  ASSERT_TRUE(fr.softening());
  const int nt = pl.p.mesh.n_tris();
  const double e0 = f_t / E;
  double dissipated = 0, eps = 0;
  std::vector<double> omega_seen(nt, 0.0);
  for (int k = 1; k <= 100000 && eps < 1; ++k) {
    eps = e0 * (1 + 0.005 * k);  // up past full damage in steps of e0 / 200
    stretch(pl, eps);
    fr.break_pass(lat, pl.u.data(), pl.v.data(), pl.phi.data(), 0.0, k);
    for (const DamageStep& d : fr.last_damaged()) {
      EXPECT_DOUBLE_EQ(d.before, omega_seen[d.triangle]);
      omega_seen[d.triangle] = d.after;
      dissipated +=
          (d.after - d.before) * triangle_linear_energy(lat.elements, lat.nodes, d.triangle,
                                                        pl.u.data(), pl.v.data(), pl.phi.data());
    }
    bool all_released = true;
    for (int e = 0; e < nt; ++e) all_released = all_released && fr.released_triangles()[e];
    if (all_released) break;
  }
  // Closed form: sum over triangles of A_e t G_F / w_e, w_e the extent along x (the
  // principal direction of the stretch); every triangle here spans one cell, w_e = h.
  double expected = 0;
  for (int e = 0; e < nt; ++e) {
    EXPECT_NEAR(fr.softening()->band_width(e), h, 1e-12 * h) << e;
    EXPECT_EQ(fr.triangle_weights()[e], 0.0);
    expected += 0.5 * h * h * thickness * G_F / h;
  }
  // The strain steps are finite: each step's damage is booked at the energy of its end, so the
  // sum exceeds the integral of U d(omega) by O(step): 3.2e-4 relative with steps of e0 / 200
  // (1.3e-2 with steps growing to e0 / 2).
  EXPECT_NEAR(dissipated, expected, 1e-3 * expected);
  EXPECT_GE(dissipated, expected);
  // Every spring has lost all its triangles: nothing is left.
  for (int s = 0; s < lat.n_springs(); ++s) EXPECT_EQ(lat.springs.state[s], SpringState::broken);
}

// A distributed run's shadow takes the damage steps and states that the ranks' updates found
// (Fracture::apply_damage) instead of running the update: the lattice it leaves (blocks,
// states, frame weights), its log, contacts, weights and softening states must be those of the
// pass that found them, at every step of a pull in which damage grows unevenly and triangles
// are released; a step that does not start from the triangle's damage is refused.
TEST(SofteningTriangles, DamageStepsAppliedAsGivenLeaveWhatThePassThatFoundThemLeft) {
  const double h = 0.01;
  test::PlateSpec spec;
  spec.thickness = thickness;
  spec.material = test::concrete();
  spec.material.E = E;
  spec.material.nu = nu;
  spec.lx = 6 * h;
  spec.ly = 3 * h;
  spec.nx = 6;
  spec.ny = 3;
  Problem p = test::plate(spec);
  add_element_blocks(p.mesh, p.fe, p.lattice);
  Lattice found = p.lattice, given = p.lattice;
  Fracture pass(found, p.mesh, softening_options()), shadow(given, p.mesh, softening_options());
  const int n = found.n_nodes();
  std::vector<double> u(n), v(n), phi(n, 0.0);
  const double e0 = f_t / E;
  int released = 0, damaged_steps = 0;
  for (int k = 1; k <= 400; ++k) {
    // A stretch that grows faster near x = 3h (the band), with a shear that varies along y.
    for (int a = 0; a < n; ++a) {
      const double x = found.nodes.x0[a], y = found.nodes.y0[a];
      const double g = 1.0 + 2.0 * std::exp(-std::pow((x - 3 * h) / h, 2));
      u[a] = 0.25 * k * e0 * g * x;
      v[a] = -nu * 0.02 * k * e0 * y + 0.3 * e0 * x * std::sin(0.01 * k + y / h);
      phi[a] = 1e-5 * std::sin(0.1 * k + x / h);
    }
    pass.break_pass(found, u.data(), v.data(), phi.data(), 1e-6 * k, k);
    std::vector<TriangleSofteningState> states;
    for (const DamageStep& d : pass.last_damaged())
      states.push_back(pass.softening()->state(d.triangle));
    if (pass.last_damaged().empty()) continue;
    ++damaged_steps;
    shadow.apply_damage(given, pass.last_damaged(), states, u.data(), v.data(), phi.data(),
                        1e-6 * k, k);
    ASSERT_EQ(shadow.last_damaged().size(), pass.last_damaged().size());
  }
  for (std::uint8_t r : pass.released_triangles()) released += r;
  EXPECT_GT(damaged_steps, 50);
  EXPECT_GT(released, 3);
  EXPECT_EQ(found.springs.block, given.springs.block);
  EXPECT_EQ(found.springs.state, given.springs.state);
  EXPECT_EQ(found.springs.frame_weight, given.springs.frame_weight);
  EXPECT_EQ(pass.triangle_weights(), shadow.triangle_weights());
  EXPECT_EQ(pass.released_triangles(), shadow.released_triangles());
  ASSERT_EQ(pass.log().size(), shadow.log().size());
  EXPECT_GT(pass.log().size(), 3u);
  for (std::size_t k = 0; k < pass.log().size(); ++k) {
    const BreakEvent &a = pass.log()[k], &b = shadow.log()[k];
    EXPECT_EQ(a.spring, b.spring);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.strain, b.strain);
    EXPECT_EQ(a.mode, b.mode);
  }
  EXPECT_EQ(pass.contact().size(), shadow.contact().size());
  for (int e = 0; e < p.mesh.n_tris(); ++e) {
    const TriangleSofteningState a = pass.softening()->state(e), b = shadow.softening()->state(e);
    if (a.omega == 0)
      continue;  // below the onset the pass raises histories the shadow is not given
    EXPECT_EQ(a.kappa, b.kappa);
    EXPECT_EQ(a.omega, b.omega);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.eps_f, b.eps_f);
    EXPECT_EQ(a.onset, b.onset);
  }
  // A step from another damage than the triangle's is a bug of the caller.
  int live = -1;
  for (int e = 0; e < p.mesh.n_tris() && live < 0; ++e)
    if (!shadow.released_triangles()[e]) live = e;
  ASSERT_GE(live, 0);
  const double omega = shadow.softening()->damage(live);
  TriangleSofteningState st = shadow.softening()->state(live);
  st.omega = std::min(1.0, omega + 0.1);
  EXPECT_THROW(shadow.apply_damage(given, {{live, omega + 0.05, st.omega}}, {st}, u.data(),
                                   v.data(), phi.data(), 1.0, 999),
               InternalError);
}

// In a localised crack band the strain along the crack is that of the unloading material
// beside it, a few eps_0, while the strain across it grows to eps_f: the band deforms in
// uniaxial strain, not in the uniaxial stress the law is calibrated in. Its triangles store
// U = 1/2 E / (1 - nu^2) eps^2 per unit volume (plane stress) instead of 1/2 E eps^2, and
// since the damage dissipates U d(omega), the band dissipates G_F / (1 - nu^2) per unit crack
// area: +4.2 % for nu = 0.2 (docs/fracture.md §5, measured in the structured notched strip).
TEST(SofteningTriangles, UniaxialStrainDissipatesGfOverOneMinusNuSquared) {
  const double h = 0.01;
  Plate pl = softening_plate(h);
  Lattice& lat = pl.p.lattice;
  Fracture fr(lat, pl.p.mesh, softening_options());
  const int nt = pl.p.mesh.n_tris();
  const double e0 = f_t / E;
  double dissipated = 0, eps = 0;
  bool all_released = false;
  for (int k = 1; k <= 100000 && !all_released; ++k) {
    eps = e0 * (1 + 0.005 * k);
    const auto& nd = lat.nodes;
    for (int a = 0; a < nd.size(); ++a) {
      pl.u[a] = eps * nd.x0[a];  // u = eps x, v = 0: uniaxial strain along x
      pl.v[a] = 0.0;
    }
    fr.break_pass(lat, pl.u.data(), pl.v.data(), pl.phi.data(), 0.0, k);
    for (const DamageStep& d : fr.last_damaged())
      dissipated +=
          (d.after - d.before) * triangle_linear_energy(lat.elements, lat.nodes, d.triangle,
                                                        pl.u.data(), pl.v.data(), pl.phi.data());
    all_released = true;
    for (int e = 0; e < nt; ++e) all_released = all_released && fr.released_triangles()[e];
  }
  ASSERT_TRUE(all_released);
  // Closed form: the law dissipates the integral of 1/2 E kappa^2 d(omega) = G_F / w_e per
  // unit volume in uniaxial stress; here kappa = eps_x (the largest principal stretch, along
  // x) and U = 1/2 E / (1 - nu^2) eps_x^2 V, so the sum is 1 / (1 - nu^2) times that.
  double uniaxial_stress = 0;
  for (int e = 0; e < nt; ++e) {
    EXPECT_NEAR(fr.softening()->band_width(e), h, 1e-12 * h) << e;
    uniaxial_stress += 0.5 * h * h * thickness * G_F / h;
  }
  const double expected = uniaxial_stress / (1 - nu * nu);
  // Finite strain steps: the same O(step) excess as in uniaxial stress (3.2e-4 there).
  EXPECT_NEAR(dissipated, expected, 1e-3 * expected);
  EXPECT_GT(dissipated, 1.03 * uniaxial_stress);  // distinguishable from the calibration
}

TEST(SofteningTriangles, UnloadingKeepsTheDamageAndTheSpringsAreTheDamagedAssembly) {
  const double h = 0.01;
  Plate pl = softening_plate(h);
  Lattice& lat = pl.p.lattice;
  Fracture fr(lat, pl.p.mesh, softening_options());
  const double e0 = f_t / E, ef = 2 * G_F / (f_t * h);
  const double peak = e0 + 0.3 * (ef - e0);
  stretch(pl, peak);
  fr.break_pass(lat, pl.u.data(), pl.v.data(), pl.phi.data(), 0.0, 1);
  const int nt = pl.p.mesh.n_tris();
  const double omega = TriangleSoftening::damage_of(peak, e0, ef);
  ASSERT_GT(omega, 0.1);
  for (int e = 0; e < nt; ++e) EXPECT_NEAR(fr.softening()->damage(e), omega, 1e-12);
  // Every spring's triangles have lost omega: the VTU's damage field says so.
  for (int s = 0; s < lat.n_springs(); ++s)
    EXPECT_NEAR(lat.springs.frame_weight[s], 1 - omega, 1e-12);
  const std::string vtu =
      springs_vtu(lat, pl.u.data(), pl.v.data(), pl.phi.data(), VtuFormat::ascii);
  const std::size_t at = vtu.find("Name=\"damage\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(vtu.substr(vtu.find('>', at) + 1)), omega, 1e-8);
  // Unload to half: no change (secant unloading); reload to the old peak: none either.
  for (double eps : {0.5 * peak, 0.0, peak}) {
    stretch(pl, eps);
    EXPECT_EQ(fr.break_pass(lat, pl.u.data(), pl.v.data(), pl.phi.data(), 0.0, 2), 0) << eps;
  }
  // The springs hold (1 - omega) K_e of every triangle: their forces at a random displacement
  // equal those of an independent FE assembly of the triangles, scaled by 1 - omega.
  const Eigen::SparseMatrix<double> K = (1 - omega) * assemble_fe_stiffness(pl.p.mesh, pl.p.fe);
  const int n = lat.n_nodes();
  Eigen::VectorXd d = Eigen::VectorXd::Random(3 * n);
  std::vector<double> du(n), dv(n), dp(n), fu(n), fv(n), fp(n);
  for (int a = 0; a < n; ++a) {
    du[a] = 1e-6 * d[3 * a];
    dv[a] = 1e-6 * d[3 * a + 1];
    dp[a] = 1e-6 * d[3 * a + 2];
  }
  SpringForceKernel kernel;
  kernel.compute(lat, du.data(), dv.data(), dp.data(), fu.data(), fv.data(), fp.data());
  const Eigen::VectorXd Kd = K * (1e-6 * d);
  double worst = 0;
  for (int a = 0; a < n; ++a)
    worst = std::max({worst, std::abs(fu[a] + Kd[3 * a]), std::abs(fv[a] + Kd[3 * a + 1]),
                      std::abs(fp[a] + Kd[3 * a + 2])});
  EXPECT_LT(worst, 1e-12 * Kd.lpNorm<Eigen::Infinity>());
}

TEST(SofteningTriangles, ATriangleLargerThanTwiceTheCharacteristicLengthIsRefused) {
  // l_ch = E G_F / f_t^2 = 0.333 m: cells of 0.8 m have diagonals of 1.13 m > 2 l_ch;
  // cells of 0.3 m, diagonals of 0.42 m, are accepted.
  Plate pl = softening_plate(0.8);
  EXPECT_THROW(Fracture(pl.p.lattice, pl.p.mesh, softening_options()), InputError);
  Plate ok = softening_plate(0.3);
  EXPECT_NO_THROW(Fracture(ok.p.lattice, ok.p.mesh, softening_options()));
}

}  // namespace
}  // namespace lsma

namespace lsma {
namespace {

// The notched strip of examples/notched_strip pulled to full separation: the softening
// triangles dissipate the fracture energy of the ligament, G_F x 0.04 m x 0.05 m, within the
// excess of damage off the band and of the band's uniaxial strain (measured: lsma +5.9 %, cst
// +6.2 % on the 4 mm mesh; lsma +8.2 % on the 2 mm one, docs/fracture.md §5), and the ledger
// holds. With the brittle critical strain the same strip dissipates about 1 J/m^2.
TEST(SofteningTriangles, NotchedStripDissipatesTheFractureEnergyOfItsLigament) {
  for (const char* model : {"lsma", "cst"}) {
    SCOPED_TRACE(model);
    Deck d = read_deck(LSMA_SOURCE_DIR "/examples/notched_strip/notched_strip.toml");
    d.model = std::string(model) == "cst" ? ElementModel::cst : ElementModel::lsma;
    Problem p = build_problem(d);
    const DynamicRunResult r = run_dynamic(p, "", {});
    EXPECT_TRUE(r.ledger_check.ok()) << r.ledger_check.violations_text();
    const double per_area = r.energy.softening_dissipation / (0.04 * 0.05);
    EXPECT_GT(per_area, 0.95 * G_F);
    EXPECT_LT(per_area, 1.10 * G_F);
    EXPECT_LT(r.energy.elastic, 1e-2 * r.energy.external_work);  // fully separated
  }
}

}  // namespace
}  // namespace lsma
