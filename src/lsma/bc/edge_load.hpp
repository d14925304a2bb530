// The consistent nodal load of a uniform line load on one straight boundary edge a->b: the
// one rule behind fixed edge tractions (boundary_conditions.hpp) and follower loads
// (follower_load.hpp). With F the edge's total force and e = x_b - x_a the edge vector
// (reference or current), each end takes F / 2, and a lattice with phi adds the corner
// moments of the element's edge displacement:
//   M_b = -M_a = factor (F_x e_y - F_y e_x) / 12,
// factor = Lattice::edge_moment_factor (1 for Allman's quadratic normal displacement, the
// work-equivalent moments of paper Eq. 15's mid-side reconstruction; alpha_b = 3/2 for OPT;
// 0 without phi). Only the normal component of F makes moments: a tangential load does no
// work on the quadratic normal displacement.
#pragma once

namespace lsma {

/// Adds the consistent load of total force (Fx, Fy) on edge a->b to the nodal arrays fx, fy,
/// moment; f_cross_e = F_x e_y - F_y e_x with e the edge vector (for a normal load F this is
/// |F| |e|; the caller forms it, in the way its own load is exact). Generic in the scalar
/// (Newton's complex-step tangent).
template <class T>
void add_consistent_edge_load(int a, int b, const T& Fx, const T& Fy, const T& f_cross_e,
                              double moment_factor, T* fx, T* fy, T* moment) {
  fx[a] += 0.5 * Fx;
  fy[a] += 0.5 * Fy;
  fx[b] += 0.5 * Fx;
  fy[b] += 0.5 * Fy;
  if (moment_factor != 0.0) {
    const T m = moment_factor * f_cross_e / 12.0;
    moment[b] += m;
    moment[a] -= m;
  }
}

}  // namespace lsma
