// Every array of the VTU files read back by VTK itself (python3-vtk9): the test writes a state
// of a plate (a finite rotation with a random strain field, random rotations and velocities,
// damaged and released triangles, broken springs) as ASCII and as binary Float32 and Float64,
// dumps the solver's arrays as JSON, and tests/output/vtu_readback.py compares each array the
// reader returns with them or with the field it forms itself (docs of the script): Float64 to
// 1e-12, Float32 to the rounding of a double to the nearest float. To show the comparison can
// fail, for either precision a copy with two velocity components swapped in the JSON and a
// copy of the file with one array's offset pointing at another array of the same size must
// both be refused.
// Skipped when python3-vtk9 was not found at configure time (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli_process.hpp"
#include "../support/scenes.hpp"
#include "lsma/lattice/spring_measures.hpp"
#include "lsma/output/vtu_writer.hpp"
#include "lsma/run/vtu_frame.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;
using lsma::test::read_text;
using lsma::test::write_text;

struct Written {
  fs::path dir;
  nlohmann::json expected;
};

#ifdef LSMA_PYTHON_VTK
// precision: the binary files' floating-point type, checked by the script ("": ASCII).
int readback(const fs::path& dir, double tol, const std::string& precision) {
  char t[32];
  std::snprintf(t, sizeof t, "%.3g", tol);
  const std::string cmd = std::string(LSMA_PYTHON_VTK) + " '" + LSMA_SOURCE_DIR +
                          "/tests/output/vtu_readback.py' '" + dir.string() + "' " + t + " " +
                          precision;
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
#endif

TEST(VtuReadback, VtkReadsEveryArrayBackAsTheSolverHasIt) {
#ifndef LSMA_PYTHON_VTK
  GTEST_SKIP() << "python3-vtk9 (with numpy) was not found when CMake configured the tests: "
                  "install it (scripts/install-deps.sh) and reconfigure to run this test";
#else
  Problem p = test::plate({.model = ElementModel::lsma,
                           .plane = PlaneState::strain,
                           .thickness = 0.01,
                           .material = test::steel(),
                           .lx = 0.3,
                           .ly = 0.2,
                           .nx = 6,
                           .ny = 4});
  Lattice& lat = p.lattice;
  const NodeArrays& nd = lat.nodes;
  const int n = lat.n_nodes(), m = lat.n_springs();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> r(-1, 1);
  // A rotation of 0.5 rad with a random strain of order 1e-3 on top; random phi and velocities.
  const double c = std::cos(0.5), s = std::sin(0.5);
  std::vector<double> u(n), v(n), phi(n), vu(n), vv(n), vphi(n);
  for (int a = 0; a < n; ++a) {
    const double X = nd.x0[a], Y = nd.y0[a];
    u[a] = c * X - s * Y - X + 5e-5 * r(rng);
    v[a] = s * X + c * Y - Y + 5e-5 * r(rng);
    phi[a] = 0.5 + 1e-3 * r(rng);
    vu[a] = r(rng), vv[a] = 3 * r(rng), vphi[a] = 100 * r(rng);
  }
  const FrameTriangles tris = frame_triangles(p);
  std::vector<double> weight(tris.size());
  for (int e = 0; e < tris.size(); ++e)
    weight[e] = e % 5 == 0 ? 0.0 : e % 3 ? 1.0 : 0.5 + 0.4 * r(rng);
  for (int k = 0; k < m; k += 7) lat.springs.state[k] = SpringState::broken;
  lat.springs.frame_weight.resize(m);
  for (int k = 0; k < m; ++k) lat.springs.frame_weight[k] = 0.5 + 0.5 * std::abs(r(rng));

  const fs::path dir = fs::temp_directory_path() / "lsma_vtu_readback";
  fs::remove_all(dir);
  const LatticeFrame f{.lattice = &lat,
                       .triangles = &tris,
                       .u = u.data(),
                       .v = v.data(),
                       .phi = phi.data(),
                       .vu = vu.data(),
                       .vv = vv.data(),
                       .vphi = vphi.data(),
                       .corotated = true,
                       .triangle_weight = &weight};
  const SpringMeasures sm = spring_measures(lat, u.data(), v.data(), phi.data());
  nlohmann::json x = {{"x0", nd.x0},
                      {"y0", nd.y0},
                      {"u", u},
                      {"v", v},
                      {"phi", phi},
                      {"vu", vu},
                      {"vv", vv},
                      {"vphi", vphi},
                      {"mass", nd.mass},
                      {"triangles", p.mesh.tri},
                      {"weight", weight},
                      {"E", p.fe.region_material[0].E},
                      {"nu", p.fe.region_material[0].nu},
                      {"plane_strain", true},
                      {"spring_i", lat.springs.i},
                      {"spring_j", lat.springs.j},
                      {"frame_weight", lat.springs.frame_weight},
                      {"normal_force", sm.normal_force},
                      {"shear_force", sm.shear_force},
                      {"moment_i", sm.moment_i}};
  std::vector<int> broken(m);
  for (int k = 0; k < m; ++k) broken[k] = lat.springs.state[k] == SpringState::broken;
  x["broken"] = broken;
  // Binary: the exact doubles (Float64) or their nearest floats (Float32, within 2^-24
  // relative; the script's bound); ASCII: their 9 significant digits.
  const fs::path ascii = dir / "ascii";
  fs::create_directories(ascii);
  write_text(ascii / "lattice.vtu", lattice_vtu(f, VtuFormat::ascii));
  write_text(ascii / "springs.vtu",
             springs_vtu(lat, u.data(), v.data(), phi.data(), VtuFormat::ascii));
  write_text(ascii / "expected.json", x.dump());
  EXPECT_EQ(readback(ascii, 1e-8, ""), 0) << "ascii";
  for (VtuPrecision precision : {VtuPrecision::float32, VtuPrecision::float64}) {
    const std::string name(to_string(precision));
    SCOPED_TRACE(name);
    const fs::path d = dir / name;
    fs::create_directories(d);
    write_text(d / "lattice.vtu", lattice_vtu(f, VtuFormat::binary, precision));
    write_text(d / "springs.vtu",
               springs_vtu(lat, u.data(), v.data(), phi.data(), VtuFormat::binary, precision));
    write_text(d / "expected.json", x.dump());
    EXPECT_EQ(readback(d, 1e-12, name), 0);
    std::printf("vtu_readback.py: the three refusals that follow are expected\n");
    // Float64 does not pass as Float32 (the types are checked), nor the other way round.
    EXPECT_EQ(readback(d, 1e-12, precision == VtuPrecision::float32 ? "float64" : "float32"), 1);

    // The same check refuses a swapped component ...
    const fs::path bad = dir / ("bad_" + name);
    fs::create_directories(bad);
    fs::copy(d / "lattice.vtu", bad / "lattice.vtu");
    fs::copy(d / "springs.vtu", bad / "springs.vtu");
    nlohmann::json swapped = x;
    std::swap(swapped["vu"], swapped["vv"]);
    write_text(bad / "expected.json", swapped.dump());
    EXPECT_EQ(readback(bad, 1e-12, name), 1);
    // ... and an offset pointing at the wrong array (rotation's at the damage fraction's).
    write_text(bad / "expected.json", x.dump());
    std::string vtu = read_text(bad / "lattice.vtu");
    auto offset_at = [&](const std::string& array) {
      const std::size_t at = vtu.find("offset=\"", vtu.find("Name=\"" + array + "\"")) + 8;
      return std::make_pair(at, vtu.find('"', at) - at);
    };
    const auto [at, len] = offset_at("rotation");
    const auto [from, from_len] = offset_at("damage_fraction");
    const std::string other = vtu.substr(from, from_len);
    ASSERT_NE(vtu.substr(at, len), other);
    vtu.replace(at, len, other);
    write_text(bad / "lattice.vtu", vtu);
    EXPECT_EQ(readback(bad, 1e-12, name), 1);
  }
  fs::remove_all(dir);
#endif
}

}  // namespace
}  // namespace lsma
