// Crack paths from the broken springs of a lattice, in the reference configuration: the
// notch crack's main path, its branches, its deviation from the centre line and its tip
// history. Pure post-processing of the break log; no simulation state is read except the
// springs' end nodes and the nodes' reference coordinates.
//
// Definitions (these go into the docs):
//  - Mean spring length h: the mean reference length |x0_j - x0_i| over all springs of the
//    lattice. The defaults below are multiples of h.
//  - Crack graph: one vertex per broken spring, placed at the spring's reference midpoint.
//    Two broken springs are joined when they are two edges of the same mesh triangle (a crack
//    enters a triangle through one broken edge and leaves through another); spring (i, j) is
//    mesh edge {i, j}. The edge weight is the distance between the two midpoints. A spring
//    listed more than once in the events counts once, at its earliest time.
//  - Root: of the broken springs whose midpoint lies within `tip_tolerance` of the notch tip,
//    the nearest to the tip (ties: the lowest spring id). No such spring: no crack
//    (branches 0, empty paths) and every broken spring is isolated.
//  - Notch crack: the connected component of the root. `broken_in_crack` is its size; all
//    other broken springs are `isolated_broken` (microcracks and detached cracks).
//  - Tree: the shortest-path tree of the notch crack from the root (Dijkstra on the edge
//    weights; ties go to the lower spring id, so the tree does not depend on event order).
//    Path length of a vertex = its distance from the root along the tree.
//  - Main path: the tree path from the root to the vertex with the largest path length (ties:
//    the lowest spring id), as the polyline of the midpoints, root first. The notch tip itself
//    is not a point of the polyline.
//  - Branches: the tree is pruned of short spurs. The degree of a vertex is its number of tree
//    neighbours; the root counts one more, for the notch it is attached to. The spur of a leaf
//    (a non-root vertex without children) is the tree path from the leaf up to its nearest
//    ancestor of degree >= 3; a leaf with no such ancestor has no spur (it ends the stem) and
//    is never pruned, nor is the main path's end. The leaf with the shortest spur shorter than
//    `min_branch_length` is removed with its spur (the junction stays), and this repeats until
//    no spur is shorter. `branches` = the number of leaves of the pruned tree other than the
//    root: a straight crack gives 1, a Y gives 2, a crack of a single spring gives 0.
//  - Branch paths: a decomposition of the pruned tree into polylines. The first is the main
//    path; then, for each other leaf in order of decreasing path length (ties: lower spring id),
//    the path from the leaf's nearest vertex already on an earlier polyline out to the leaf
//    (that vertex first). So branch_paths.size() == branches (none for a one-spring crack).
//  - Deviation: the signed angle between the centre-line direction d and a chord c from the
//    notch tip, atan2(c.l, c.d) in degrees, where l is the loaded-side direction made exactly
//    perpendicular to d: positive toward the loaded side. `deviation_deg` uses the chord to the
//    main path's end. `max_deviation_deg` is, over the main-path points at least
//    `min_branch_length` from the tip, the chord angle of largest magnitude (sign kept); 0 when
//    there are no such points.
//  - Tip history: a(t) = the largest distance from the notch tip among the notch-crack springs
//    broken at times <= t; the tip is that spring's midpoint (ties: the earlier break, then
//    the lower spring id).
//    `tip_history` holds one step per break time of the notch crack at which a grows (and the
//    first break time), so events at the same time are taken together. `crack_length` = a at
//    the last break; `main_path_length` = arc length of the main-path polyline.
//  - Speeds: with t0, t1 the first and last break times of the notch crack and w =
//    `speed_window`, max_front_speed = max over t in [t0 + w, t1] of (a(t) - a(t - w)) / w (only
//    windows within the run, so the first break's distance from the tip is not counted as
//    growth); when t1 - t0 < w it is the mean speed. mean_tip_speed = (a(t1) - a(t0)) / (t1 - t0),
//    0 when t1 == t0. The front a(t) jumps when the crack links up with damage that broke ahead
//    of it, so it can outrun any wave. The running tip of the main crack reaches main-path
//    point k once the path's springs 0..k have all broken (a tip joined to the notch); a_run(t)
//    = the largest distance from the notch tip over the points reached (main_tip_history).
//    max_tip_speed is the same windowed maximum of a_run(t).
// Everything is deterministic: no result depends on the order of the events beyond their times
// or on the iteration order of any hash container.
#pragma once

#include <array>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "lsma/fracture/break_event.hpp"
#include "lsma/lattice/lattice.hpp"
#include "lsma/mesh/tri_mesh.hpp"

namespace lsma {

struct CrackFrame {
  double tip_x = 0, tip_y = 0;        // notch tip [m], reference configuration
  double dir_x = 1, dir_y = 0;        // centre line into the ligament (mode-I crack direction)
  double loaded_x = 0, loaded_y = 1;  // toward the loaded side, perpendicular to dir
  // Shortest spur that counts as a branch [m]; <= 0: 3 mean spring lengths.
  double min_branch_length = 0;
  // Largest distance of the root spring's midpoint from the tip [m]; <= 0: 3 mean spring lengths.
  double tip_tolerance = 0;
  // Window of the tip speed [s]. No default: the caller must pass a value > 0 (e.g. the time
  // a Rayleigh wave needs to run a few spring lengths).
  double speed_window = std::numeric_limits<double>::quiet_NaN();
};

struct TipStep {
  double time;  // [s]
  double a;     // crack length: distance of the farthest broken spring from the tip [m]
  double x, y;  // that spring's reference midpoint [m]
};

using Polyline = std::vector<std::array<double, 2>>;

struct CrackAnalysis {
  double deviation_deg = 0;
  double max_deviation_deg = 0;
  int branches = 0;
  double max_tip_speed = 0;     // [m/s] of the main crack's running tip (see Speeds)
  double max_front_speed = 0;   // [m/s] of a(t), the farthest broken spring of the notch crack
  double mean_tip_speed = 0;    // [m/s]
  double crack_length = 0;      // a at the last break [m]
  double main_path_length = 0;  // arc length of main_path [m]
  int broken_in_crack = 0;
  int isolated_broken = 0;
  Polyline main_path;                  // root first
  std::vector<Polyline> branch_paths;  // branch_paths[0] == main_path when branches >= 1
  std::vector<TipStep> tip_history;
  std::vector<std::array<double, 2>> main_tip_history;  // (time, a_run) of the running tip
  std::vector<int> crack_springs;                       // the notch crack's springs, sorted
  int root_spring = -1, main_end_spring = -1;
  // The values used (defaults resolved) [m].
  double mean_spring_length = 0, min_branch_length = 0, tip_tolerance = 0;

  /// Keys: deviation_deg, max_deviation_deg, branches, max_tip_speed, mean_tip_speed,
  /// crack_length, main_path_length, broken_in_crack, isolated_broken, main_path [[x,y],...],
  /// branch_paths [[[x,y],...],...], tip_history [[t,a],...], mean_spring_length,
  /// min_branch_length.
  nlohmann::json to_json() const;
};

/// Analyses the broken springs of `events` (spring ids of `lat`, whose springs are the edges of
/// `mesh`). Throws InputError for a spring id out of range, a zero or parallel frame direction,
/// or a missing / non-positive speed_window.
CrackAnalysis analyse_crack(const TriMesh& mesh, const Lattice& lat,
                            const std::vector<BreakEvent>& events, const CrackFrame& frame);

}  // namespace lsma
