#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/io/deck.hpp"
#include "lsma/verify/arrival_picking.hpp"
#include "lsma/verify/waves_study.hpp"

namespace lsma {
namespace {

const WaveMaterial aluminium{70e9, 0.33, 2700};  // Table 2, first row

// A smooth pulse and its copy delayed by a known, non-integer number of samples.
std::vector<double> gaussian_derivative(int n, double centre, double width) {
  std::vector<double> s(n);
  for (int k = 0; k < n; ++k) {
    const double x = (k - centre) / width;
    s[k] = -x * std::exp(-0.5 * x * x);
  }
  return s;
}

TEST(ArrivalPicking, CrossCorrelationRecoversAKnownFractionalDelay) {
  for (double delay : {1.0, 37.3, 123.77, 401.5}) {
    for (double width : {8.0, 25.0}) {
      const auto a = gaussian_derivative(1200, 150.0, width);
      const auto b = gaussian_derivative(1200, 150.0 + delay, width);
      const double picked = cross_correlation_delay(a, b, 0, 1199);
      // Parabolic refinement: the bias shrinks like (1/width)^2; 0.01 samples at width 8.
      EXPECT_NEAR(picked, delay, width < 10 ? 1e-2 : 2e-3)
          << "delay " << delay << " width " << width;
    }
  }
}

TEST(ArrivalPicking, CrossCorrelationIgnoresAmplitudeAndSignOfTheDelay) {
  const auto a = gaussian_derivative(800, 500.0, 12.0);
  auto b = gaussian_derivative(800, 410.25, 12.0);
  for (auto& x : b) x *= 0.3;
  EXPECT_NEAR(cross_correlation_delay(a, b, -700, 700), -89.75, 1e-2);
}

TEST(ArrivalPicking, CrossCorrelationGivesNanWhenThePeakIsOutsideTheSearchedLags) {
  const auto a = gaussian_derivative(400, 100.0, 10.0);
  const auto b = gaussian_derivative(400, 250.0, 10.0);
  EXPECT_TRUE(std::isnan(cross_correlation_delay(a, b, 0, 100)));
  EXPECT_TRUE(std::isnan(cross_correlation_delay({}, b, 0, 100)));
}

TEST(ArrivalPicking, PhaseDelayOfAToneBurstTakesTheWholePeriodsFromTheReference) {
  const double dt = 1e-3, omega = 2 * M_PI * 20.0;  // period 50 samples
  const double shift = 0.1375;                      // s = 137.5 samples
  auto burst = [&](double t0) {
    std::vector<double> s(2000);
    for (int k = 0; k < 2000; ++k) {
      const double t = k * dt - t0;
      const double w = t > 0 && t < 0.2 ? std::sin(M_PI * t / 0.2) : 0.0;
      s[k] = w * w * std::sin(omega * t);
    }
    return s;
  };
  const auto a = burst(0.2), b = burst(0.2 + shift);
  EXPECT_NEAR(phase_delay(a, b, dt, omega, shift + 0.01), shift, 1e-9);
  EXPECT_NEAR(phase_delay(a, b, dt, omega, shift - 0.02), shift, 1e-9);
}

TEST(WaveSpeeds, TheoryIsThePlaneStrainFormula) {
  // Table 2's theory column for the first material.
  EXPECT_NEAR(theory_speed(aluminium, WaveType::p), 6197.82, 0.01);
  EXPECT_NEAR(theory_speed(aluminium, WaveType::s), 3121.95, 0.01);
}

// A reduced pulse run (shorter pulse, shorter strip) of one material: every model, both
// waves, within 0.5 % of the continuum speeds.
TEST(WaveSpeeds, ReducedPulseRunsMeasureBothSpeedsOfEveryModelWithinHalfAPercent) {
  WaveGeometry g;
  g.pulse_cells = 40;
  g.separation_pulses = 3.0;
  for (ElementModel model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt})
    for (WaveType w : {WaveType::p, WaveType::s}) {
      const WaveRun r = run_wave_pulse(model, aluminium, w, g);
      EXPECT_NEAR(r.measured, theory_speed(aluminium, w), 0.005 * theory_speed(aluminium, w))
          << to_string(model) << " " << to_string(w);
      EXPECT_EQ(r.x2_cells - r.x1_cells, 120);
    }
}

// The committed wave decks run on their own through the program (`lsma run`): the delay
// between the two receiver probes of timeseries.csv gives the continuum speed of the deck's
// material, C_P = sqrt(E (1 - nu) / (rho (1 + nu) (1 - 2 nu))) or C_S = sqrt(E / (2 rho
// (1 + nu))), within the half percent of the reduced study runs above. The deck's drive is its
// own table (sin^4 sampled every tau / 40), not the study's samples at the step times.
TEST(WaveDecks, LsmaRunOfACommittedDeckMeasuresTheContinuumSpeedFromItsProbes) {
  for (const std::string w : {"p", "s"}) {
    const std::string path = LSMA_SOURCE_DIR "/examples/waves/wave_" + w + ".toml";
    const Deck deck = read_deck(path);
    ASSERT_EQ(deck.materials.size(), 1u);
    const double E = deck.materials[0].E, nu = deck.materials[0].nu,
                 rho = deck.materials[0].density;
    const double c = w == "p" ? std::sqrt(E * (1 - nu) / (rho * (1 + nu) * (1 - 2 * nu)))
                              : std::sqrt(E / (2 * rho * (1 + nu)));
    double x1 = -1, x2 = -1;
    for (const auto& set : deck.sets) (set.name == "x1" ? x1 : x2) = set.box[0];
    ASSERT_GT(x2, x1);

    const auto out = std::filesystem::temp_directory_path() /
                     ("lsma_wave_" + w + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(out);
    const std::string cmd =
        std::string(LSMA_EXE) + " run --quiet " + path + " --out " + out.string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream summary(out / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(summary);
    const double dt = j["dynamics"]["dt"].get<double>();
    const long steps = j["dynamics"]["steps"].get<long>();

    // The probes' columns, by name; one row per step (csv_interval = 1).
    std::ifstream csv(out / "timeseries.csv");
    std::string line;
    std::getline(csv, line);
    std::vector<std::string> names;
    {
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) names.push_back(cell);
    }
    const std::string q = w == "p" ? "u" : "v";
    int c1 = -1, c2 = -1, ct = -1;
    for (int k = 0; k < static_cast<int>(names.size()); ++k) {
      if (names[k] == "x1_" + q) c1 = k;
      if (names[k] == "x2_" + q) c2 = k;
      if (names[k] == "time") ct = k;
    }
    ASSERT_TRUE(c1 >= 0 && c2 >= 0 && ct >= 0) << line;
    std::vector<double> s1, s2, t;
    while (std::getline(csv, line)) {
      std::stringstream ss(line);
      std::vector<double> row;
      for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::stod(cell));
      t.push_back(row[ct]);
      s1.push_back(row[c1]);
      s2.push_back(row[c2]);
    }
    std::filesystem::remove_all(out);
    ASSERT_EQ(static_cast<long>(s1.size()), steps + 1);
    EXPECT_NEAR(t.back(), steps * dt, 1e-9 * t.back());
    // The pulse has passed x2 by the end, and has not reached it in the first tenth.
    EXPECT_GT(*std::max_element(s2.begin(), s2.end()), 0.5e-6);
    EXPECT_LT(std::abs(s2[s2.size() / 10]), 1e-9);

    const double delay = dt * cross_correlation_delay(s1, s2, 1, static_cast<int>(s2.size()) - 2);
    const double measured = (x2 - x1) / delay;
    EXPECT_NEAR(measured, c, 0.005 * c) << w << " wave: " << measured << " m/s against " << c;
  }
}

// The study overrides some keys of the committed decks and relies on the rest (the report says
// plane strain, alternating diagonals, ...): a deck of another shape is refused, naming it.
TEST(WaveDecks, TheStudyRefusesADeckOfAnotherShape) {
  const auto data =
      std::filesystem::temp_directory_path() / ("lsma_wave_data_" + std::to_string(::getpid()));
  std::filesystem::remove_all(data);
  std::filesystem::create_directories(data / "examples" / "waves");
  std::filesystem::create_directories(data / "scripts");
  std::ifstream in(LSMA_SOURCE_DIR "/examples/waves/wave_p.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string deck = text.str();
  const auto at = deck.find("plane = \"strain\"");
  ASSERT_NE(at, std::string::npos);
  deck.replace(at, 16, "plane = \"stress\"");
  const auto path = data / "examples" / "waves" / "wave_p.toml";
  std::ofstream(path) << deck;
  const char* saved = std::getenv("LSMA_DATA_DIR");
  const std::string restore = saved ? saved : "";
  ::setenv("LSMA_DATA_DIR", data.c_str(), 1);
  std::string message;
  try {
    run_wave_pulse(ElementModel::lsma, aluminium, WaveType::p);
  } catch (const InputError& e) {
    message = e.what();
  }
  if (saved)
    ::setenv("LSMA_DATA_DIR", restore.c_str(), 1);
  else
    ::unsetenv("LSMA_DATA_DIR");
  std::filesystem::remove_all(data);
  EXPECT_NE(message.find(path.string() + ": the waves study needs"), std::string::npos) << message;
  EXPECT_NE(message.find("plane strain"), std::string::npos) << message;
}

// The lattice is consistent: its Bloch phase velocity tends to the continuum speed as the
// wavelength grows, with the second-order error of a lumped-mass linear lattice.
TEST(WaveDispersion, BlochPhaseVelocityTendsToTheoryAtLongWavelength) {
  for (ElementModel model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt})
    for (WaveType w : {WaveType::p, WaveType::s}) {
      const auto d = bloch_dispersion(model, aluminium, w, 1e-3, 2, {25, 50, 100, 1000});
      const double e25 = std::abs(d[0].ratio - 1), e50 = std::abs(d[1].ratio - 1),
                   e100 = std::abs(d[2].ratio - 1);
      EXPECT_LT(std::abs(d[3].ratio - 1), 1e-4) << to_string(model) << " " << to_string(w);
      // OPT's shear wave is far less dispersive at these wavelengths: its small error has no
      // clean second-order rate to check.
      if (model == ElementModel::opt && w == WaveType::s) continue;
      EXPECT_NEAR(e25 / e50, 4.0, 0.4) << to_string(model) << " " << to_string(w);
      EXPECT_NEAR(e50 / e100, 4.0, 0.2) << to_string(model) << " " << to_string(w);
      EXPECT_LT(d[2].ratio, 1.0) << "the lattice is slower than the continuum";
    }
}

// The strip's mean mode is the unbounded lattice's plane wave: the Bloch curve does not
// depend on how many cells the symmetry rows enclose.
TEST(WaveDispersion, BlochCurveDoesNotDependOnTheCellsAcross) {
  for (ElementModel model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt})
    for (WaveType w : {WaveType::p, WaveType::s}) {
      const auto a = bloch_dispersion(model, aluminium, w, 1e-3, 1, {6, 12, 40});
      const auto b = bloch_dispersion(model, aluminium, w, 1e-3, 3, {6, 12, 40});
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(a[k].ratio, b[k].ratio, 1e-10) << to_string(model) << to_string(w);
    }
}

// For the P wave every lattice point lies on a symmetry line, so phi = 0 there, and Allman's
// triangle with phi = 0 is the constant-strain triangle: both models give one P curve.
TEST(WaveDispersion, PWaveBlochCurveOfLsmaEqualsCst) {
  const auto a =
      bloch_dispersion(ElementModel::lsma, aluminium, WaveType::p, 1e-3, 2, {4, 8, 30, 120});
  const auto b =
      bloch_dispersion(ElementModel::cst, aluminium, WaveType::p, 1e-3, 2, {4, 8, 30, 120});
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[k].ratio, b[k].ratio, 1e-12);
}

// A tone burst measures the phase velocity the Bloch analysis (with the time step) predicts.
TEST(WaveDispersion, ToneBurstPhaseVelocityMatchesTheFullyDiscreteBlochCurve) {
  for (ElementModel model : {ElementModel::lsma, ElementModel::cst, ElementModel::opt})
    for (WaveType w : {WaveType::p, WaveType::s}) {
      const DispersionPoint p = tone_burst_point(model, aluminium, w, 12.0);
      const auto b = bloch_dispersion(model, aluminium, w, 1e-3, 2, {p.wavelength_cells}, p.dt);
      EXPECT_NEAR(p.ratio, b[0].ratio, 2e-4) << to_string(model) << " " << to_string(w);
      EXPECT_LT(p.ratio, 0.999)
          << "at 12 spacings per wavelength the lattice is visibly dispersive";
    }
}

// Without a readable waves.json (or without python3 and matplotlib) the figure hook reports
// in one line instead of failing.
TEST(WaveStudy, FigureHookSaysSoInOneLineWhenThePlotCannotBeMade) {
  const std::string note = waves_after_write("/nonexistent/lsma-waves-test");
  EXPECT_NE(note.find("waves_dispersion.png was not made"), std::string::npos) << note;
  EXPECT_EQ(note.find('\n'), std::string::npos);
}

}  // namespace
}  // namespace lsma
