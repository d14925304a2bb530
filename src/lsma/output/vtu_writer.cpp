#include "lsma/output/vtu_writer.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "lsma/lattice/spring_measures.hpp"

namespace lsma {

namespace {

void append_number(std::string& out, double x) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g ", x);
  out.append(buf, static_cast<std::size_t>(n));
}

void data_array(std::string& out, const char* name, const std::vector<double>& values) {
  out += "<DataArray type=\"Float64\" Name=\"";
  out += name;
  out += "\" format=\"ascii\">\n";
  for (double x : values) append_number(out, x);
  out += "\n</DataArray>\n";
}

}  // namespace

std::string lattice_vtu(const Lattice& lat, const double* u, const double* v, const double* phi) {
  const int n = lat.n_nodes(), m = lat.n_springs();
  const auto& nd = lat.nodes;
  const auto& sp = lat.springs;
  std::string out;
  out.reserve(static_cast<std::size_t>(n + m) * 80);
  out +=
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" +
      std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(m) + "\">\n";
  out += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (int a = 0; a < n; ++a) {
    append_number(out, nd.x0[a]);
    append_number(out, nd.y0[a]);
    out += "0\n";
  }
  out += "</DataArray>\n</Points>\n<Cells>\n";
  out += "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (int s = 0; s < m; ++s) out += std::to_string(sp.i[s]) + " " + std::to_string(sp.j[s]) + "\n";
  out += "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (int s = 0; s < m; ++s) out += std::to_string(2 * (s + 1)) + " ";
  out += "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (int s = 0; s < m; ++s) out += "3 ";  // VTK_LINE
  out += "\n</DataArray>\n</Cells>\n";

  out += "<PointData Vectors=\"displacement\" Scalars=\"rotation\">\n";
  out +=
      "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" "
      "format=\"ascii\">\n";
  for (int a = 0; a < n; ++a) {
    append_number(out, u[a]);
    append_number(out, v[a]);
    out += "0\n";
  }
  out += "</DataArray>\n";
  data_array(out, "rotation", std::vector<double>(phi, phi + n));
  data_array(out, "mass", nd.mass);
  out += "</PointData>\n<CellData Scalars=\"normal_strain\">\n";
  const SpringMeasures sm = spring_measures(lat, u, v, phi);
  data_array(out, "normal_strain", sm.normal_strain);
  data_array(out, "shear_strain", sm.shear_strain);
  data_array(out, "normal_force", sm.normal_force);
  data_array(out, "shear_force", sm.shear_force);
  data_array(out, "moment_i", sm.moment_i);
  std::vector<double> broken(m);
  for (int s = 0; s < m; ++s) broken[s] = sp.state[s] == SpringState::broken ? 1.0 : 0.0;
  data_array(out, "broken", broken);
  // The share of its stiffness a spring has lost: 1 broken, 1 - (mean 1 - omega of its
  // triangles) where they soften (fracture/softening.hpp), else 0.
  std::vector<double> damage(broken);
  if (!sp.frame_weight.empty())
    for (int s = 0; s < m; ++s)
      if (!broken[s]) damage[s] = 1.0 - sp.frame_weight[s];
  data_array(out, "damage", damage);
  out += "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

}  // namespace lsma
