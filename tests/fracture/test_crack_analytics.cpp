// Crack analytics on synthetic broken sets: the springs crossed by straight segments of a
// structured mesh, no simulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <utility>

#include "lsma/core/error.hpp"
#include "lsma/fracture/crack_analytics.hpp"
#include "lsma/mesh/structured_mesh.hpp"

namespace lsma {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double deg = pi / 180.0;

// 2 m x 1 m, 80 x 40 square cells of side h.
constexpr int nx = 80, ny = 40;
constexpr double h = 1.0 / ny;

struct Specimen {
  TriMesh mesh;
  Lattice lat;  // only the springs' end nodes and the reference coordinates are set
};

Specimen specimen(DiagonalPattern d = DiagonalPattern::alternating) {
  RectangleSpec s;
  s.lx = 2.0;
  s.ly = 1.0;
  s.nx = nx;
  s.ny = ny;
  s.diagonal = d;
  Specimen sp{rectangle_mesh(s), {}};
  sp.lat.nodes.x0 = sp.mesh.x;
  sp.lat.nodes.y0 = sp.mesh.y;
  std::set<std::pair<int, int>> edges;
  for (const auto& t : sp.mesh.tri)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  for (const auto& [a, b] : edges) {
    sp.lat.springs.i.push_back(a);
    sp.lat.springs.j.push_back(b);
  }
  return sp;
}

// Notch tip off every node, mesh line and cell centre line, so that no cut passes a node.
constexpr double tip_x = 0.2 + 0.37 * h, tip_y = 0.5 + 0.13 * h;

CrackFrame frame(double loaded_y = 1.0) {
  CrackFrame f;
  f.tip_x = tip_x;
  f.tip_y = tip_y;
  f.dir_x = 1;
  f.dir_y = 0;
  f.loaded_x = 0;
  f.loaded_y = loaded_y;
  f.speed_window = 1.0;
  return f;
}

struct Point {
  double x, y;
};

Point ray(Point from, double angle_deg, double length) {
  return {from.x + length * std::cos(angle_deg * deg), from.y + length * std::sin(angle_deg * deg)};
}

double cross(Point o, Point a, Point b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

/// Springs whose segment properly crosses the segment p-q, in increasing id.
std::vector<int> crossed_springs(const Specimen& sp, Point p, Point q) {
  std::vector<int> out;
  const auto& x = sp.lat.nodes.x0;
  const auto& y = sp.lat.nodes.y0;
  for (int s = 0; s < sp.lat.n_springs(); ++s) {
    const Point a{x[sp.lat.springs.i[s]], y[sp.lat.springs.i[s]]},
        b{x[sp.lat.springs.j[s]], y[sp.lat.springs.j[s]]};
    if (cross(p, q, a) * cross(p, q, b) < 0 && cross(a, b, p) * cross(a, b, q) < 0)
      out.push_back(s);
  }
  return out;
}

Point midpoint(const Specimen& sp, int s) {
  const auto& n = sp.lat.nodes;
  const int a = sp.lat.springs.i[s], b = sp.lat.springs.j[s];
  return {0.5 * (n.x0[a] + n.x0[b]), 0.5 * (n.y0[a] + n.y0[b])};
}

/// One event per spring; the time is the distance of its midpoint from the tip (a front at
/// unit speed), unless `time_of` says otherwise.
std::vector<BreakEvent> events_of(const Specimen& sp, const std::vector<int>& springs) {
  std::vector<BreakEvent> ev;
  for (int s : springs) {
    const Point m = midpoint(sp, s);
    BreakEvent e;
    e.spring = s;
    e.time = std::hypot(m.x - tip_x, m.y - tip_y);
    e.x = m.x;
    e.y = m.y;
    ev.push_back(e);
  }
  std::sort(ev.begin(), ev.end(),
            [](const BreakEvent& a, const BreakEvent& b) { return a.time < b.time; });
  return ev;
}

/// The spring whose midpoint is nearest to p.
int spring_near(const Specimen& sp, Point p) {
  int best = 0;
  for (int s = 1; s < sp.lat.n_springs(); ++s) {
    const Point a = midpoint(sp, s), b = midpoint(sp, best);
    if (std::hypot(a.x - p.x, a.y - p.y) < std::hypot(b.x - p.x, b.y - p.y)) best = s;
  }
  return best;
}

int spring_between(const Specimen& sp, int a, int b) {
  for (int s = 0; s < sp.lat.n_springs(); ++s)
    if (std::minmax(a, b) == std::minmax(sp.lat.springs.i[s], sp.lat.springs.j[s])) return s;
  return -1;
}

std::vector<int> joined(std::vector<int> a, const std::vector<int>& b) {
  a.insert(a.end(), b.begin(), b.end());
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  return a;
}

double distance_from_tip(const std::array<double, 2>& p) {
  return std::hypot(p[0] - tip_x, p[1] - tip_y);
}

double polyline_length(const Polyline& p) {
  double len = 0;
  for (std::size_t k = 1; k < p.size(); ++k)
    len += std::hypot(p[k][0] - p[k - 1][0], p[k][1] - p[k - 1][1]);
  return len;
}

// A spring crossing a line has its midpoint within half its extent normal to the line of it:
// <= h/2 for a horizontal line (vertical extent <= h), <= h/sqrt(2) for any line (longest
// spring h sqrt 2). A point at distance r from the tip and at most e off a ray from the tip is
// within asin(e / r) of the ray's angle.
double zigzag_bound_deg(double e, double r) { return std::asin(std::min(1.0, e / r)) / deg; }

TEST(CrackAnalytics, StraightCutIsOneBranchAlongTheCentreLine) {
  for (auto d :
       {DiagonalPattern::one_way, DiagonalPattern::alternating, DiagonalPattern::crossed}) {
    const Specimen sp = specimen(d);
    const double L = 20 * h;
    const auto cut = crossed_springs(sp, {tip_x, tip_y}, {tip_x + L, tip_y});
    const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, events_of(sp, cut), frame());
    SCOPED_TRACE(to_string(d));
    EXPECT_EQ(r.branches, 1);
    EXPECT_EQ(r.broken_in_crack, static_cast<int>(cut.size()));
    EXPECT_EQ(r.isolated_broken, 0);
    ASSERT_EQ(r.branch_paths.size(), 1u);
    EXPECT_EQ(r.branch_paths[0], r.main_path);
    // The last crossing is within one cell of the cut's end, its midpoint within h/2 of it.
    EXPECT_NEAR(r.crack_length, L, 1.5 * h);
    const double end_r = distance_from_tip(r.main_path.back());
    EXPECT_GT(end_r, L - 1.5 * h);
    EXPECT_LE(std::abs(r.deviation_deg), zigzag_bound_deg(0.5 * h, end_r));
    EXPECT_LE(std::abs(r.max_deviation_deg), zigzag_bound_deg(0.5 * h, r.min_branch_length));
    EXPECT_NEAR(r.main_path_length, polyline_length(r.main_path), 1e-12);
    EXPECT_NEAR(r.min_branch_length, 3 * r.mean_spring_length, 1e-15);
    EXPECT_GT(r.mean_spring_length, h / std::sqrt(2.0));  // half diagonals of the crossed mesh
    EXPECT_LT(r.mean_spring_length, std::sqrt(2.0) * h);
  }
}

TEST(CrackAnalytics, ThirtyDegreeCutDeviatesTowardTheLoadedSide) {
  const Specimen sp = specimen();
  const double L = 24 * h;
  const auto up = crossed_springs(sp, {tip_x, tip_y}, ray({tip_x, tip_y}, 30, L));
  const auto ev = events_of(sp, up);
  const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, ev, frame(+1));
  EXPECT_EQ(r.branches, 1);
  const double end_r = distance_from_tip(r.main_path.back());
  EXPECT_GT(end_r, L - 2 * h);
  EXPECT_NEAR(r.deviation_deg, 30, zigzag_bound_deg(h / std::sqrt(2.0), end_r));
  EXPECT_LT(zigzag_bound_deg(h / std::sqrt(2.0), end_r), 3);  // "within a few degrees"
  EXPECT_NEAR(r.max_deviation_deg, 30, zigzag_bound_deg(h / std::sqrt(2.0), r.min_branch_length));
  // The loaded side flipped: the same crack now deviates away from it.
  const CrackAnalysis flipped = analyse_crack(sp.mesh, sp.lat, ev, frame(-1));
  EXPECT_DOUBLE_EQ(flipped.deviation_deg, -r.deviation_deg);
  EXPECT_DOUBLE_EQ(flipped.max_deviation_deg, -r.max_deviation_deg);
  // A loaded-side direction not exactly perpendicular counts only by its normal part.
  CrackFrame skew = frame(+1);
  skew.loaded_x = 0.3;
  EXPECT_NEAR(analyse_crack(sp.mesh, sp.lat, ev, skew).deviation_deg, r.deviation_deg, 1e-12);
  // The mirror cut, toward the other side.
  const auto down = crossed_springs(sp, {tip_x, tip_y}, ray({tip_x, tip_y}, -30, L));
  const CrackAnalysis m = analyse_crack(sp.mesh, sp.lat, events_of(sp, down), frame(+1));
  EXPECT_NEAR(m.deviation_deg, -30,
              zigzag_bound_deg(h / std::sqrt(2.0), distance_from_tip(m.main_path.back())));
}

// A straight stem from the tip, then two arms at +-30 degrees.
std::vector<int> y_crack(const Specimen& sp, double stem, double arm_up, double arm_down) {
  const Point tip{tip_x, tip_y}, fork{tip_x + stem, tip_y};
  return joined(
      joined(crossed_springs(sp, tip, fork), crossed_springs(sp, fork, ray(fork, 30, arm_up))),
      crossed_springs(sp, fork, ray(fork, -30, arm_down)));
}

TEST(CrackAnalytics, YCrackHasTwoBranches) {
  const Specimen sp = specimen();
  const auto y = y_crack(sp, 10 * h, 14 * h, 14 * h);
  const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, events_of(sp, y), frame());
  EXPECT_EQ(r.branches, 2);
  EXPECT_EQ(r.broken_in_crack, static_cast<int>(y.size()));
  ASSERT_EQ(r.branch_paths.size(), 2u);
  EXPECT_EQ(r.branch_paths[0], r.main_path);
  // The second branch starts on the main path and is an arm: longer than the minimum.
  EXPECT_NE(std::find(r.main_path.begin(), r.main_path.end(), r.branch_paths[1].front()),
            r.main_path.end());
  EXPECT_GT(polyline_length(r.branch_paths[1]), r.min_branch_length);
  // The two ends lie on opposite arms.
  EXPECT_LT((r.branch_paths[0].back()[1] - tip_y) * (r.branch_paths[1].back()[1] - tip_y), 0);
}

TEST(CrackAnalytics, YCrackWithAnArmShorterThanTheMinimumHasOneBranch) {
  const Specimen sp = specimen();
  CrackFrame f = frame();
  f.min_branch_length = 4 * h;
  const CrackAnalysis r =
      analyse_crack(sp.mesh, sp.lat, events_of(sp, y_crack(sp, 10 * h, 14 * h, 1.0 * h)), f);
  EXPECT_EQ(r.branches, 1);
  EXPECT_EQ(r.min_branch_length, 4 * h);
  // What is left is the stem and the long (upper) arm.
  EXPECT_GT(r.deviation_deg, 0);
  // With a small enough minimum the short arm counts again.
  const auto short_arm = events_of(sp, y_crack(sp, 10 * h, 14 * h, 2.0 * h));
  EXPECT_EQ(analyse_crack(sp.mesh, sp.lat, short_arm, f).branches, 1);
  f.min_branch_length = 1.0 * h;
  EXPECT_EQ(analyse_crack(sp.mesh, sp.lat, short_arm, f).branches, 2);
}

// The root counts the notch as a neighbour: a crack running both ways from it (across the
// centre line) branches at the root, and a short side is a spur there.
TEST(CrackAnalytics, CrackRunningBothWaysFromTheTipBranchesAtTheRoot) {
  const Specimen sp = specimen();
  const auto both = [&](double down, double up) {
    return events_of(sp, crossed_springs(sp, {tip_x, tip_y - down}, {tip_x, tip_y + up}));
  };
  const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, both(12 * h, 12 * h), frame());
  EXPECT_EQ(r.branches, 2);
  EXPECT_EQ(r.branch_paths.size(), 2u);
  EXPECT_EQ(r.branch_paths[1].front(), r.main_path.front());  // both start at the root
  const CrackAnalysis one_sided = analyse_crack(sp.mesh, sp.lat, both(1.5 * h, 12 * h), frame());
  EXPECT_LT(1.5 * h + 0.5 * h, one_sided.min_branch_length);
  EXPECT_EQ(one_sided.branches, 1);
  EXPECT_NEAR(one_sided.deviation_deg, 90, zigzag_bound_deg(0.5 * h, 11 * h));
}

TEST(CrackAnalytics, NoBrokenSpringNearTheTipIsNoCrack) {
  const Specimen sp = specimen();
  const CrackAnalysis none = analyse_crack(sp.mesh, sp.lat, {}, frame());
  EXPECT_EQ(none.branches, 0);
  EXPECT_EQ(none.broken_in_crack, 0);
  EXPECT_EQ(none.isolated_broken, 0);
  EXPECT_TRUE(none.main_path.empty());
  EXPECT_TRUE(none.tip_history.empty());
  EXPECT_EQ(none.to_json()["branches"], 0);
  // A cut that starts 20 cells ahead of the tip.
  const auto far = crossed_springs(sp, {tip_x + 20 * h, tip_y}, {tip_x + 30 * h, tip_y});
  const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, events_of(sp, far), frame());
  EXPECT_EQ(r.branches, 0);
  EXPECT_EQ(r.broken_in_crack, 0);
  EXPECT_EQ(r.isolated_broken, static_cast<int>(far.size()));
  EXPECT_EQ(r.crack_length, 0);
  EXPECT_EQ(r.to_json()["main_path"].size(), 0u);
}

TEST(CrackAnalytics, BrokenSpringsAwayFromTheCrackAreIsolated) {
  const Specimen sp = specimen();
  const auto cut = crossed_springs(sp, {tip_x, tip_y}, {tip_x + 15 * h, tip_y});
  // Three single springs and a pair of edges of one triangle, all far from the cut and apart.
  std::vector<int> micro;
  for (Point p : {Point{1.5, 0.2}, Point{1.2, 0.8}, Point{0.6, 0.1}})
    micro.push_back(spring_near(sp, p));
  const auto& t = sp.mesh.tri[sp.mesh.n_tris() - 7];
  const std::vector<int> pair{spring_between(sp, t[0], t[1]), spring_between(sp, t[1], t[2])};
  const CrackAnalysis r =
      analyse_crack(sp.mesh, sp.lat, events_of(sp, joined(joined(cut, micro), pair)), frame());
  EXPECT_EQ(r.branches, 1);
  EXPECT_EQ(r.broken_in_crack, static_cast<int>(cut.size()));
  EXPECT_EQ(r.isolated_broken, 5);
  EXPECT_EQ(r.crack_springs, cut);
}

TEST(CrackAnalytics, TipSpeedOfAUniformFrontIsThatSpeed) {
  const double c = 1500.0;  // [m/s]
  for (auto d :
       {DiagonalPattern::one_way, DiagonalPattern::alternating, DiagonalPattern::crossed}) {
    SCOPED_TRACE(to_string(d));
    const Specimen sp = specimen(d);
    const double L = 40 * h;
    const auto cut = crossed_springs(sp, {tip_x, tip_y}, {tip_x + L, tip_y});
    // A front x_f = c t: each spring breaks when the front passes its midpoint.
    std::vector<BreakEvent> ev = events_of(sp, cut);
    for (auto& e : ev) e.time = std::max(0.0, e.x - tip_x) / c;
    CrackFrame f = frame();
    f.speed_window = 8 * h / c;
    const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, ev, f);
    // Midpoints are at most h/2 apart along x and h/2 off the line, so a(t) stays within
    // [c t - h/2, c t + h/2]: a difference over w is within h of c w.
    EXPECT_NEAR(r.max_tip_speed, c, h / f.speed_window);
    EXPECT_NEAR(r.max_front_speed, c, h / f.speed_window);
    const double duration = r.tip_history.back().time - r.tip_history.front().time;
    EXPECT_NEAR(r.mean_tip_speed, c, h / duration);
    EXPECT_DOUBLE_EQ(r.crack_length, r.tip_history.back().a);
    for (std::size_t k = 1; k < r.tip_history.size(); ++k) {
      EXPECT_GT(r.tip_history[k].time, r.tip_history[k - 1].time);
      EXPECT_GT(r.tip_history[k].a, r.tip_history[k - 1].a);
    }
    // A window longer than the run gives the mean speed.
    f.speed_window = 2 * duration;
    EXPECT_DOUBLE_EQ(analyse_crack(sp.mesh, sp.lat, ev, f).max_front_speed, r.mean_tip_speed);
  }
}

// Damage that broke ahead of the crack and links up with it later makes the front a(t) jump;
// the running tip moves only along springs joined to the notch, so it keeps the speed of
// the springs that break in order.
TEST(CrackAnalytics, RunningTipIgnoresDamageThatBrokeAhead) {
  const double c = 1000.0;
  const Specimen sp = specimen();
  const double L = 40 * h;
  const auto cut = crossed_springs(sp, {tip_x, tip_y}, {tip_x + L, tip_y});
  std::vector<BreakEvent> ev = events_of(sp, cut);
  for (auto& e : ev) {
    const double x = std::max(0.0, e.x - tip_x);
    // The far quarter broke at once, early: nucleation ahead of the tip.
    e.time = x > 0.75 * L ? 0.1 * L / c : x / c;
  }
  CrackFrame f = frame();
  f.speed_window = 8 * h / c;
  const CrackAnalysis r = analyse_crack(sp.mesh, sp.lat, ev, f);
  EXPECT_GT(r.max_front_speed, 2 * c);
  // The running tip jumps only when it reaches the damaged quarter: 0.25 L in one window.
  EXPECT_LT(r.max_tip_speed, (0.25 * L + 8 * h + h) / f.speed_window);
  EXPECT_GE(r.max_tip_speed, c - h / f.speed_window);
}

TEST(CrackAnalytics, OrderOfSimultaneousEventsDoesNotMatter) {
  const Specimen sp = specimen();
  std::vector<BreakEvent> ev = events_of(sp, y_crack(sp, 8 * h, 12 * h, 9 * h));
  // Few distinct times: groups of simultaneous breaks.
  for (auto& e : ev) e.time = std::floor(e.time / (3 * h)) * 1e-6;
  CrackFrame f = frame();
  f.speed_window = 2e-6;
  const std::string expected = analyse_crack(sp.mesh, sp.lat, ev, f).to_json().dump();
  std::mt19937 rng(7);
  for (int k = 0; k < 5; ++k) {
    std::shuffle(ev.begin(), ev.end(), rng);
    std::stable_sort(ev.begin(), ev.end(),
                     [](const BreakEvent& a, const BreakEvent& b) { return a.time < b.time; });
    EXPECT_EQ(analyse_crack(sp.mesh, sp.lat, ev, f).to_json().dump(), expected);
  }
  // A spring logged twice counts once, at its first time.
  ev.push_back(ev.front());
  ev.back().time += 1.0;
  EXPECT_EQ(analyse_crack(sp.mesh, sp.lat, ev, f).to_json().dump(), expected);
}

TEST(CrackAnalytics, JsonHasTheDocumentedKeys) {
  const Specimen sp = specimen();
  const auto y = y_crack(sp, 10 * h, 14 * h, 14 * h);
  const nlohmann::json j = analyse_crack(sp.mesh, sp.lat, events_of(sp, y), frame()).to_json();
  for (const char* key : {"deviation_deg", "max_deviation_deg", "branches", "max_tip_speed",
                          "mean_tip_speed", "crack_length", "broken_in_crack", "isolated_broken",
                          "main_path", "branch_paths", "tip_history"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["branch_paths"].size(), 2u);
  EXPECT_EQ(j["main_path"][0].size(), 2u);
  EXPECT_EQ(j["branch_paths"][1][0].size(), 2u);
  EXPECT_EQ(j["tip_history"][0].size(), 2u);
}

TEST(CrackAnalytics, RefusesArgumentsThatNoCallerPasses) {
  const Specimen sp = specimen();
  const auto cut = crossed_springs(sp, {tip_x, tip_y}, {tip_x + 5 * h, tip_y});
  CrackFrame f = frame();
  f.speed_window = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(analyse_crack(sp.mesh, sp.lat, events_of(sp, cut), f), InternalError);
  f = frame();
  f.loaded_x = 1;
  f.loaded_y = 0;
  EXPECT_THROW(analyse_crack(sp.mesh, sp.lat, events_of(sp, cut), f), InternalError);
  std::vector<BreakEvent> bad(1);
  bad[0].spring = sp.lat.n_springs();
  EXPECT_THROW(analyse_crack(sp.mesh, sp.lat, bad, frame()), InternalError);
}

}  // namespace
}  // namespace lsma
