// The VTU output (output/vtu_writer.hpp, output/triangle_fields.hpp, output/vtk_xml.hpp):
//  - the triangles' strain against closed forms: under an affine motion x = R(theta) (I + E) X
//    the co-rotated strain is E (the polar decomposition's stretch) and the global-frame one
//    (H + H^T) / 2; the stress against Hooke's law written out for plane stress and strain;
//    the largest principal co-rotated strain against the softening law's equivalent strain
//    (its own Green-strain eigenvalue code, fracture/softening.cpp); damage and the per-point
//    mean against the weights;
//  - the binary file (Float32, the default) at most 1/4 of the ASCII one, and with exact
//    Float64 at most 1/2, for a dynamic run of 1e4 points (doubles do not compress much: 8
//    bytes of nearly random mantissa against about 15 characters of 9 digits; only zeros,
//    repeats and integers shrink far; a float has 4 bytes, docs/deck.md [output]);
//  - every array read back by VTK itself (python3-vtk9, tests/output/vtu_readback.py) and
//    compared with the solver's arrays and with fields the script forms independently.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../support/scenes.hpp"
#include "lsma/fracture/softening.hpp"
#include "lsma/lattice/spring_measures.hpp"
#include "lsma/output/vtk_xml.hpp"
#include "lsma/output/vtu_writer.hpp"
#include "lsma/run/dynamic_run.hpp"
#include "lsma/run/vtu_frame.hpp"

namespace lsma {
namespace {

namespace fs = std::filesystem;

constexpr double E_steel = 210e9, nu_steel = 0.3;

Problem steel(PlaneState plane, int nx, int ny) {
  return test::plate({.model = ElementModel::lsma,
                      .plane = plane,
                      .thickness = 0.01,
                      .material = test::steel(),
                      .lx = 0.3,
                      .ly = 0.2,
                      .nx = nx,
                      .ny = ny,
                      .diagonal = DiagonalPattern::alternating});
}

// x = R(theta) (I + S) X + t with S symmetric: u = x - X.
struct Affine {
  std::vector<double> u, v;
  Affine(const NodeArrays& nd, double theta, double sxx, double syy, double sxy) {
    const double c = std::cos(theta), s = std::sin(theta);
    for (int a = 0; a < nd.size(); ++a) {
      const double X = nd.x0[a], Y = nd.y0[a];
      const double px = X + sxx * X + sxy * Y, py = Y + sxy * X + syy * Y;
      u.push_back(c * px - s * py - X + 0.01);
      v.push_back(s * px + c * py - Y - 0.02);
    }
  }
};

TEST(TriangleFields, CorotatedStrainOfAnAffineMotionIsItsStretchAndTheGlobalOneItsSmallStrain) {
  Problem p = steel(PlaneState::stress, 3, 2);
  const FrameTriangles tris = frame_triangles(p);
  const NodeArrays& nd = p.lattice.nodes;
  const double theta = 0.7, sxx = 2e-3, syy = -1e-3, sxy = 5e-4;
  const Affine f(nd, theta, sxx, syy, sxy);
  // The global frame: H = R (I + S) - I.
  const double c = std::cos(theta), s = std::sin(theta);
  const double H11 = c * (1 + sxx) - s * sxy - 1, H12 = c * sxy - s * (1 + syy);
  const double H21 = s * (1 + sxx) + c * sxy, H22 = s * sxy + c * (1 + syy) - 1;
  for (int e = 0; e < tris.size(); ++e) {
    const auto co = triangle_strain(tris.corners, nd, e, f.u.data(), f.v.data(), true);
    EXPECT_NEAR(co[0], sxx, 1e-13) << e;
    EXPECT_NEAR(co[1], syy, 1e-13) << e;
    EXPECT_NEAR(co[2], sxy, 1e-13) << e;
    const auto gl = triangle_strain(tris.corners, nd, e, f.u.data(), f.v.data(), false);
    EXPECT_NEAR(gl[0], H11, 1e-13) << e;
    EXPECT_NEAR(gl[1], H22, 1e-13) << e;
    EXPECT_NEAR(gl[2], 0.5 * (H12 + H21), 1e-13) << e;
  }
  // A rigid motion: no strain in the co-rotated frame.
  const Affine rigid(nd, 2.5, 0, 0, 0);
  for (int e = 0; e < tris.size(); ++e)
    for (double x : triangle_strain(tris.corners, nd, e, rigid.u.data(), rigid.v.data(), true))
      EXPECT_NEAR(x, 0.0, 1e-14);
}

TEST(TriangleFields, StressIsHookesLawOfThePlaneStateWithItsOutOfPlaneNormal) {
  for (PlaneState plane : {PlaneState::stress, PlaneState::strain}) {
    SCOPED_TRACE(to_string(plane));
    Problem p = steel(plane, 3, 2);
    const FrameTriangles tris = frame_triangles(p);
    const NodeArrays& nd = p.lattice.nodes;
    const double exx = 1e-3, eyy = -4e-4, exy = 3e-4;
    const Affine f(nd, 0.0, exx, eyy, exy);
    const TriangleFields tf = triangle_fields(tris, nd, f.u.data(), f.v.data(), false);
    const double E = E_steel, nu = nu_steel, G = E / (2 * (1 + nu));
    double sxx, syy, szz, ezz;
    if (plane == PlaneState::stress) {
      sxx = E / (1 - nu * nu) * (exx + nu * eyy);
      syy = E / (1 - nu * nu) * (eyy + nu * exx);
      szz = 0;
      ezz = -nu / (1 - nu) * (exx + eyy);
    } else {
      const double l = E * nu / ((1 + nu) * (1 - 2 * nu));
      sxx = l * (exx + eyy) + 2 * G * exx;
      syy = l * (exx + eyy) + 2 * G * eyy;
      szz = l * (exx + eyy);
      ezz = 0;
    }
    const double expected_stress[9] = {sxx, 2 * G * exy, 0, 2 * G * exy, syy, 0, 0, 0, szz};
    const double expected_strain[9] = {exx, exy, 0, exy, eyy, 0, 0, 0, ezz};
    for (int e = 0; e < tris.size(); ++e)
      for (int k = 0; k < 9; ++k) {
        EXPECT_NEAR(tf.stress[9 * e + k], expected_stress[k], 1e-9 * std::abs(sxx)) << e << k;
        EXPECT_NEAR(tf.strain[9 * e + k], expected_strain[k], 1e-15) << e << k;
      }
  }
}

TEST(TriangleFields, LargestPrincipalCorotatedStrainIsTheSofteningLawsEquivalentStrain) {
  Problem p = test::softening_plate({"c", 30e9, 0.2, 2400, 0}, 0.01, 4, 3);
  const NodeArrays& nd = p.lattice.nodes;
  TriangleSoftening soft(
      p.lattice.elements, nd, p.mesh.tri_region,
      {{"c", 30e9, 3e6, 100.0, RateLaw::none, SofteningMeasure::principal_strain, 0.2, false}});
  // A finite rotation and a random strain field of order 1e-2.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> r(-1e-4, 1e-4);
  Affine f(nd, 0.4, 0, 0, 0);
  for (int a = 0; a < nd.size(); ++a) f.u[a] += r(rng), f.v[a] += r(rng);
  for (int e = 0; e < p.lattice.elements.n_tris(); ++e) {
    const auto [exx, eyy, exy] =
        triangle_strain(p.lattice.elements, nd, e, f.u.data(), f.v.data(), true);
    const double e1 = 0.5 * (exx + eyy) + std::hypot(0.5 * (exx - eyy), exy);
    const double eq = soft.equivalent_strain(e, f.u.data(), f.v.data());
    EXPECT_GT(std::abs(eq), 1e-6) << e;
    EXPECT_NEAR(e1, eq, 1e-12 * std::abs(eq)) << e;
  }
}

TEST(TriangleFields, DamageIsWhatTheTrianglesLostAndEachPointHasTheMeanOfItsTriangles) {
  Problem p = steel(PlaneState::stress, 3, 2);
  const FrameTriangles tris = frame_triangles(p);
  const NodeArrays& nd = p.lattice.nodes;
  const Affine f(nd, 0.0, 1e-3, 2e-4, 0);
  std::vector<double> w(tris.size());
  for (int e = 0; e < tris.size(); ++e) w[e] = e % 3 == 0 ? 0.0 : 1.0 - 0.1 * e;
  const TriangleFields intact = triangle_fields(tris, nd, f.u.data(), f.v.data(), false);
  const TriangleFields tf = triangle_fields(tris, nd, f.u.data(), f.v.data(), false, &w);
  std::vector<double> sum(nd.size(), 0.0);
  std::vector<int> count(nd.size(), 0);
  for (int e = 0; e < tris.size(); ++e) {
    EXPECT_EQ(tf.damage[e], 1.0 - w[e]);
    EXPECT_EQ(intact.damage[e], 0.0);
    for (int k = 0; k < 9; ++k) {
      EXPECT_EQ(tf.strain[9 * e + k], intact.strain[9 * e + k]);  // kinematic
      EXPECT_NEAR(tf.stress[9 * e + k], w[e] * intact.stress[9 * e + k], 1e-6);
    }
    for (int a : p.mesh.tri[e]) sum[a] += 1.0 - w[e], ++count[a];
  }
  for (int a = 0; a < nd.size(); ++a) {
    ASSERT_GT(count[a], 0);
    EXPECT_NEAR(tf.point_damage[a], sum[a] / count[a], 1e-15) << a;
  }
}

// The appended data of a binary VTU as VTK reads it: the arrays' offsets in the XML, each
// array's header (number of blocks, block size, last partial block, compressed sizes) and
// its blocks, inflated. Checked here against the values written, so that the format is pinned
// down also where python3-vtk9 is missing.
TEST(VtkXml, AppendedArraysAreZlibBlocksBehindAUInt64HeaderAtTheirOffsets) {
  std::vector<double> big(3 * VtkXmlFile::block_size / 8 + 5),
      one_block(VtkXmlFile::block_size / 8);
  for (std::size_t k = 0; k < big.size(); ++k) big[k] = std::sin(0.1 * k);
  for (std::size_t k = 0; k < one_block.size(); ++k) one_block[k] = -1.0 * k;
  const std::int32_t ints[5] = {3, -1, 4, 1, -5};
  VtkXmlFile f(VtuFormat::binary, "UnstructuredGrid", VtuPrecision::float64);
  f.array("big", 1, big.data(), big.size());
  f.array("full", 3, one_block.data(), one_block.size());
  f.array("ints", 0, ints, 5);
  const std::string file = f.finish();
  EXPECT_NE(file.find("header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\""),
            std::string::npos);
  const std::size_t start = file.find("<AppendedData encoding=\"raw\">\n_");
  ASSERT_NE(start, std::string::npos);
  const char* data = file.data() + start + std::string("<AppendedData encoding=\"raw\">\n_").size();
  auto offset_of = [&](const std::string& name) {
    const std::size_t at = file.find("Name=\"" + name + "\"");
    const std::size_t o = file.find("offset=\"", at) + 8;
    return std::stoul(file.substr(o));
  };
  auto inflate = [&](std::size_t offset, std::size_t blocks_expected, std::size_t last) {
    std::uint64_t h[3];
    std::memcpy(h, data + offset, sizeof h);
    EXPECT_EQ(h[0], blocks_expected);
    EXPECT_EQ(h[1], VtkXmlFile::block_size);
    EXPECT_EQ(h[2], last);
    std::vector<std::uint64_t> sizes(h[0]);
    std::memcpy(sizes.data(), data + offset + 24, 8 * h[0]);
    std::string out;
    std::size_t at = offset + 24 + 8 * h[0];
    for (std::size_t b = 0; b < h[0]; ++b) {
      std::vector<Bytef> buf(h[1]);
      uLongf n = static_cast<uLongf>(buf.size());
      EXPECT_EQ(uncompress(buf.data(), &n, reinterpret_cast<const Bytef*>(data + at), sizes[b]),
                Z_OK);
      EXPECT_EQ(n, b + 1 < h[0] || h[2] == 0 ? h[1] : h[2]);
      out.append(reinterpret_cast<const char*>(buf.data()), n);
      at += sizes[b];
    }
    return out;
  };
  const std::string b = inflate(offset_of("big"), 4, 40);
  ASSERT_EQ(b.size(), 8 * big.size());
  EXPECT_EQ(std::memcmp(b.data(), big.data(), b.size()), 0);
  const std::string o = inflate(offset_of("full"), 1, 0);
  ASSERT_EQ(o.size(), 8 * one_block.size());
  EXPECT_EQ(std::memcmp(o.data(), one_block.data(), o.size()), 0);
  const std::string i = inflate(offset_of("ints"), 1, 20);
  ASSERT_EQ(i.size(), sizeof ints);
  EXPECT_EQ(std::memcmp(i.data(), ints, sizeof ints), 0);
}

// A Float32 file: the floating-point arrays say Float32 and hold 4 bytes per value, each the
// nearest float (within half a float ulp, 2^-24 relative, of the double), the integers are
// untouched; the Float64 file says Float64.
TEST(VtkXml, Float32ArraysHoldTheNearestFloatsAndIntegersKeepTheirType) {
  std::vector<double> x(1000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = std::exp(0.05 * k - 20.0) * std::sin(1.3 * k);
  const std::int32_t ints[3] = {7, -2, 123456789};
  for (VtuPrecision precision : {VtuPrecision::float32, VtuPrecision::float64}) {
    SCOPED_TRACE(to_string(precision));
    VtkXmlFile f(VtuFormat::binary, "UnstructuredGrid", precision);
    f.array("x", 1, x.data(), x.size());
    f.array("ints", 0, ints, 3);
    const std::string file = f.finish();
    const bool f32 = precision == VtuPrecision::float32;
    EXPECT_NE(file.find(std::string("<DataArray type=\"") + (f32 ? "Float32" : "Float64") +
                        "\" Name=\"x\""),
              std::string::npos);
    EXPECT_NE(file.find("<DataArray type=\"Int32\" Name=\"ints\""), std::string::npos);
    const char* data = file.data() + file.find("<AppendedData encoding=\"raw\">\n_") +
                       std::string("<AppendedData encoding=\"raw\">\n_").size();
    // One block each: header [1, block_size, bytes, compressed size], then the block.
    std::uint64_t h[4];
    std::memcpy(h, data, sizeof h);
    const std::size_t width = f32 ? 4 : 8;
    ASSERT_EQ(h[0], 1u);
    ASSERT_EQ(h[2], width * x.size());
    std::vector<Bytef> buf(h[2]);
    uLongf n = static_cast<uLongf>(buf.size());
    ASSERT_EQ(uncompress(buf.data(), &n, reinterpret_cast<const Bytef*>(data + 32), h[3]), Z_OK);
    ASSERT_EQ(n, h[2]);
    for (std::size_t k = 0; k < x.size(); ++k) {
      double got;
      if (f32) {
        float g;
        std::memcpy(&g, buf.data() + 4 * k, 4);
        got = g;
        EXPECT_LE(std::abs(got - x[k]), std::ldexp(std::abs(x[k]), -24)) << k;
        // The nearest: neither neighbouring float is closer.
        EXPECT_LE(std::abs(got - x[k]), std::abs(std::nextafter(g, 2.0f * g) - x[k])) << k;
        EXPECT_LE(std::abs(got - x[k]), std::abs(std::nextafter(g, -2.0f * g) - x[k])) << k;
      } else {
        std::memcpy(&got, buf.data() + 8 * k, 8);
        EXPECT_EQ(got, x[k]) << k;
      }
    }
    const char* second = data + 32 + h[3];
    std::uint64_t hi[4];
    std::memcpy(hi, second, sizeof hi);
    ASSERT_EQ(hi[2], sizeof ints);
    std::int32_t back[3];
    uLongf ni = sizeof back;
    ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(back), &ni,
                         reinterpret_cast<const Bytef*>(second + 32), hi[3]),
              Z_OK);
    EXPECT_EQ(std::memcmp(back, ints, sizeof ints), 0);
  }
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("lsma_vtu_" + name + "_" +
                      std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A steel plate of 100 x 100 points under a step load on its right side, run for 100 steps;
// its final VTU files as ASCII and as binary of either precision.
TEST(VtuWriter, BinaryFilesAreAtMostAQuarterOfTheAsciiOnesAt1e4PointsAndHalfWithFloat64) {
  const std::string more =
      "[[support]]\nset = \"left\"\nfix = [\"u\", \"v\", \"phi\"]\n"
      "[[load]]\nset = \"right\"\ntype = \"total\"\nfx = 2e5\nfy = 1e5\n"
      "time = { kind = \"step\", t0 = 0.0 }\n"
      "[analysis]\ntype = \"dynamic\"\nend_time = 1e-4\n";
  const char* files[2] = {"lattice.vtu", "springs.vtu"};
  const char* output[3] = {"vtu_format = \"ascii\"\n",
                           "vtu_format = \"binary\"\nvtu_precision = \"float64\"\n",
                           ""};  // the default: binary, float32
  std::uintmax_t sizes[3][2];
  for (int c = 0; c < 3; ++c) {
    Problem p = test::plate({.model = ElementModel::lsma,
                             .plane = PlaneState::stress,
                             .thickness = 0.01,
                             .material = test::steel(),
                             .lx = 1.0,
                             .ly = 1.0,
                             .nx = 99,
                             .ny = 99},
                            more + "[output]\n" + output[c]);
    ASSERT_EQ(p.lattice.n_nodes(), 10000);
    ASSERT_EQ(p.deck.output.vtu_precision, c == 1 ? VtuPrecision::float64 : VtuPrecision::float32);
    const fs::path dir = fresh_dir("size" + std::to_string(c));
    const DynamicRunResult r = run_dynamic(p, dir.string(), {});
    ASSERT_GT(r.steps, 20);
    for (int k = 0; k < 2; ++k) sizes[c][k] = fs::file_size(dir / files[k]);
    fs::remove_all(dir);
  }
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(files[k]);
    const auto ratio = [&](int c) {
      return static_cast<double>(sizes[c][k]) / static_cast<double>(sizes[0][k]);
    };
    std::printf("%s: ascii %ju bytes, binary float64 %ju (%.3f), binary float32 %ju (%.3f)\n",
                files[k], sizes[0][k], sizes[1][k], ratio(1), sizes[2][k], ratio(2));
    EXPECT_LE(4 * sizes[2][k], sizes[0][k]);
    EXPECT_LE(2 * sizes[1][k], sizes[0][k]);
  }
}

}  // namespace
}  // namespace lsma
