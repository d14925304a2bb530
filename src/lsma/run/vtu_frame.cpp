#include "lsma/run/vtu_frame.hpp"

#include "lsma/fem/material.hpp"

namespace lsma {

FrameTriangles frame_triangles(const Problem& p) {
  FrameTriangles t;
  t.corners.tri = p.mesh.tri;
  t.region = p.mesh.tri_region;
  for (const Material& m : p.fe.region_material) {
    const Eigen::Matrix3d D = elasticity_matrix(m.E, m.nu, p.fe.plane);
    PlaneElasticity e;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) e.D[3 * r + c] = D(r, c);
    e.nu = m.nu;
    e.plane_strain = p.fe.plane == PlaneState::strain;
    t.elasticity.push_back(e);
  }
  return t;
}

}  // namespace lsma
