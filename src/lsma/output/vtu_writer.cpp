#include "lsma/output/vtu_writer.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include "lsma/core/error.hpp"
#include "lsma/lattice/spring_measures.hpp"
#include "lsma/output/vtk_xml.hpp"

namespace lsma {

namespace {

constexpr std::uint8_t vtk_line = 3, vtk_triangle = 5;

// The piece's opening, the points at their reference positions, and the cells: `corners`
// nodes per cell, of VTK type `type`.
void points_and_cells(VtkXmlFile& f, const NodeArrays& nd, const std::vector<std::int32_t>& conn,
                      int corners, std::uint8_t type) {
  const int n = nd.size();
  const std::size_t m = conn.size() / corners;
  f.xml() += "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(n) +
             "\" NumberOfCells=\"" + std::to_string(m) + "\">\n<Points>\n";
  std::vector<double> xyz(3 * static_cast<std::size_t>(n), 0.0);
  for (int a = 0; a < n; ++a) {
    xyz[3 * a] = nd.x0[a];
    xyz[3 * a + 1] = nd.y0[a];
  }
  f.array("", 3, xyz.data(), xyz.size());
  f.xml() += "</Points>\n<Cells>\n";
  f.array("connectivity", 0, conn.data(), conn.size());
  std::vector<std::int32_t> offsets(m);
  for (std::size_t c = 0; c < m; ++c) offsets[c] = static_cast<std::int32_t>(corners * (c + 1));
  f.array("offsets", 0, offsets.data(), m);
  const std::vector<std::uint8_t> types(m, type);
  f.array("types", 0, types.data(), m);
  f.xml() += "</Cells>\n";
}

// (a, b, 0) per point.
std::vector<double> planar_vector(const double* a, const double* b, int n) {
  std::vector<double> out(3 * static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    out[3 * k] = a[k];
    out[3 * k + 1] = b[k];
  }
  return out;
}

void close_piece(VtkXmlFile& f) { f.xml() += "</Piece>\n</UnstructuredGrid>\n"; }

}  // namespace

std::string lattice_vtu(const LatticeFrame& fr, VtuFormat format, VtuPrecision precision) {
  LSMA_REQUIRE(fr.lattice && fr.triangles && fr.u && fr.v && fr.phi, "lattice_vtu: no state");
  const Lattice& lat = *fr.lattice;
  const NodeArrays& nd = lat.nodes;
  const int n = lat.n_nodes(), nt = fr.triangles->size();
  VtkXmlFile f(format, "UnstructuredGrid", precision);
  std::vector<std::int32_t> conn(3 * static_cast<std::size_t>(nt));
  for (int e = 0; e < nt; ++e)
    for (int k = 0; k < 3; ++k) conn[3 * e + k] = fr.triangles->corners.tri[e][k];
  points_and_cells(f, nd, conn, 3, vtk_triangle);

  const TriangleFields tf =
      triangle_fields(*fr.triangles, nd, fr.u, fr.v, fr.corotated, fr.triangle_weight);
  const bool velocity = fr.vu && fr.vv && fr.vphi;
  f.xml() += "<PointData Vectors=\"displacement\" Scalars=\"damage_fraction\">\n";
  const std::vector<double> d = planar_vector(fr.u, fr.v, n);
  f.array("displacement", 3, d.data(), d.size());
  f.array("rotation", 1, fr.phi, n);
  if (velocity) {
    const std::vector<double> vel = planar_vector(fr.vu, fr.vv, n);
    f.array("velocity", 3, vel.data(), vel.size());
    f.array("angular_velocity", 1, fr.vphi, n);
  }
  f.array("damage_fraction", 1, fr.point_damage ? fr.point_damage : tf.point_damage.data(), n);
  f.array("mass", 1, nd.mass.data(), n);
  f.xml() += "</PointData>\n<CellData Tensors=\"stress\" Scalars=\"damage\">\n";
  f.array("strain", 9, tf.strain.data(), tf.strain.size());
  f.array("stress", 9, tf.stress.data(), tf.stress.size());
  f.array("damage", 1, tf.damage.data(), tf.damage.size());
  f.xml() += "</CellData>\n";
  close_piece(f);
  return f.finish();
}

std::string springs_vtu(const Lattice& lat, const double* u, const double* v, const double* phi,
                        VtuFormat format, VtuPrecision precision, const std::vector<int>* cells) {
  const int n = lat.n_nodes(), m = cells ? static_cast<int>(cells->size()) : lat.n_springs();
  const auto& sp = lat.springs;
  auto spring = [&](int c) { return cells ? (*cells)[c] : c; };
  VtkXmlFile f(format, "UnstructuredGrid", precision);
  std::vector<std::int32_t> conn(2 * static_cast<std::size_t>(m));
  for (int c = 0; c < m; ++c) {
    conn[2 * c] = sp.i[spring(c)];
    conn[2 * c + 1] = sp.j[spring(c)];
  }
  points_and_cells(f, lat.nodes, conn, 2, vtk_line);
  f.xml() += "<PointData Vectors=\"displacement\" Scalars=\"rotation\">\n";
  const std::vector<double> d = planar_vector(u, v, n);
  f.array("displacement", 3, d.data(), d.size());
  f.array("rotation", 1, phi, n);
  f.xml() += "</PointData>\n<CellData Scalars=\"normal_strain\">\n";
  const SpringMeasures sm = spring_measures(lat, u, v, phi);
  auto shown = [&](const std::vector<double>& all) {
    if (!cells) return all;
    std::vector<double> out(m);
    for (int c = 0; c < m; ++c) out[c] = all[spring(c)];
    return out;
  };
  f.array("normal_strain", 1, shown(sm.normal_strain).data(), m);
  f.array("shear_strain", 1, shown(sm.shear_strain).data(), m);
  f.array("normal_force", 1, shown(sm.normal_force).data(), m);
  f.array("shear_force", 1, shown(sm.shear_force).data(), m);
  f.array("moment_i", 1, shown(sm.moment_i).data(), m);
  std::vector<double> broken(m);
  for (int c = 0; c < m; ++c) broken[c] = sp.state[spring(c)] == SpringState::broken ? 1.0 : 0.0;
  f.array("broken", 1, broken.data(), m);
  // The share of its stiffness a spring has lost: 1 broken, 1 - (mean 1 - omega of its
  // triangles) where they soften (fracture/softening.hpp), else 0.
  std::vector<double> damage(broken);
  if (!sp.frame_weight.empty())
    for (int c = 0; c < m; ++c)
      if (!broken[c]) damage[c] = 1.0 - sp.frame_weight[spring(c)];
  f.array("damage", 1, damage.data(), m);
  f.xml() += "</CellData>\n";
  close_piece(f);
  return f.finish();
}

namespace {
// The declarations of the arrays in `section` (<PointData ...> ... </PointData>) of a piece,
// as the .pvtu declares them: <PDataArray type, Name, NumberOfComponents/>, the section's own
// attributes (Vectors=, Scalars=, ...) kept.
std::string declared_arrays(const std::string& piece, const std::string& section) {
  const std::size_t open = piece.find("<" + section);
  LSMA_REQUIRE(open != std::string::npos, "pvtu_index: the piece has no " + section);
  const std::size_t open_end = piece.find('>', open), close = piece.find("</" + section, open);
  std::string out = "<P" + piece.substr(open + 1, open_end - open) + "\n";
  for (std::size_t at = piece.find("<DataArray", open_end); at < close;
       at = piece.find("<DataArray", at + 1)) {
    const std::size_t end = piece.find('>', at);
    std::string decl;
    for (const char* key : {"type", "Name", "NumberOfComponents"}) {
      const std::string k = std::string(" ") + key + "=\"";
      const std::size_t p = piece.find(k, at);
      if (p == std::string::npos || p > end) continue;
      const std::size_t q = piece.find('"', p + k.size());
      decl += piece.substr(p, q + 1 - p);
    }
    out += "<PDataArray" + decl + "/>\n";
  }
  return out + "</P" + section + ">\n";
}
}  // namespace

std::string pvtu_index(const std::string& piece, const std::vector<std::string>& piece_files) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PUnstructuredGrid "
      "GhostLevel=\"0\">\n";
  out += declared_arrays(piece, "PointData");
  out += declared_arrays(piece, "CellData");
  // The points' type, from the piece's <Points> array.
  const std::size_t points = piece.find("<Points>");
  const std::size_t type = piece.find(" type=\"", points);
  LSMA_REQUIRE(points != std::string::npos && type != std::string::npos,
               "pvtu_index: the piece has no points");
  const std::size_t type_end = piece.find('"', type + 7);
  out += "<PPoints>\n<PDataArray" + piece.substr(type, type_end + 1 - type) +
         " NumberOfComponents=\"3\"/>\n</PPoints>\n";
  for (const std::string& f : piece_files) out += "<Piece Source=\"" + f + "\"/>\n";
  return out + "</PUnstructuredGrid>\n</VTKFile>\n";
}

}  // namespace lsma
