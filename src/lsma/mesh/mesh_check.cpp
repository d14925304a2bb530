// TEMPORARY STUB (helper writes the real one)
#include "lsma/mesh/mesh_check.hpp"
#include <utility>
namespace lsma {
void finalize_mesh(TriMesh& mesh) {
  for (int e = 0; e < mesh.n_tris(); ++e) if (mesh.signed_area(e) < 0) std::swap(mesh.tri[e][1], mesh.tri[e][2]);
  if (mesh.tri_region.empty()) { mesh.tri_region.assign(mesh.tri.size(), 0); mesh.region_names = {""}; }
}
}
