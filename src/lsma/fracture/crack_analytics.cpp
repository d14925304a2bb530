#include "lsma/fracture/crack_analytics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <queue>
#include <string>
#include <tuple>
#include <utility>

#include "lsma/core/error.hpp"

namespace lsma {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double rad_to_deg = 180.0 / 3.14159265358979323846;

struct Frame {
  double tx, ty, dx, dy, lx, ly;  // tip, unit centre line, unit loaded side (exactly _|_ d)
  /// Signed chord angle from the tip to (x, y) [deg], positive toward the loaded side.
  double angle_deg(double x, double y) const {
    const double cx = x - tx, cy = y - ty;
    return std::atan2(cx * lx + cy * ly, cx * dx + cy * dy) * rad_to_deg;
  }
  double distance(double x, double y) const { return std::hypot(x - tx, y - ty); }
};

Frame checked_frame(const CrackFrame& f) {
  const double nd = std::hypot(f.dir_x, f.dir_y);
  LSMA_REQUIRE(nd > 0 && std::isfinite(nd), "crack analytics: the centre-line direction is zero");
  Frame r{f.tip_x, f.tip_y, f.dir_x / nd, f.dir_y / nd, 0, 0};
  const double along = f.loaded_x * r.dx + f.loaded_y * r.dy;
  const double px = f.loaded_x - along * r.dx, py = f.loaded_y - along * r.dy;
  const double np = std::hypot(px, py);
  LSMA_REQUIRE(np > 1e-9 * std::hypot(f.loaded_x, f.loaded_y) && std::isfinite(np),
               "crack analytics: the loaded-side direction is zero or parallel to the centre line");
  r.lx = px / np;
  r.ly = py / np;
  LSMA_REQUIRE(f.speed_window > 0 && std::isfinite(f.speed_window),
               "crack analytics: speed_window must be given, > 0 [s]");
  return r;
}

/// Spring id of every mesh edge {a, b}, a < b, found by binary search in the sorted spring keys.
class EdgeSprings {
 public:
  explicit EdgeSprings(const Lattice& lat) {
    keys_.reserve(lat.n_springs());
    for (int s = 0; s < lat.n_springs(); ++s) {
      const int a = lat.springs.i[s], b = lat.springs.j[s];
      keys_.push_back({std::min(a, b), std::max(a, b), s});
    }
    std::sort(keys_.begin(), keys_.end());
  }
  int find(int a, int b) const {
    const std::array<int, 3> key{std::min(a, b), std::max(a, b), -1};
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
    if (it == keys_.end() || (*it)[0] != key[0] || (*it)[1] != key[1]) return -1;
    return (*it)[2];
  }

 private:
  std::vector<std::array<int, 3>> keys_;
};

struct Graph {
  std::vector<int> spring;            // vertex -> spring id, increasing
  std::vector<double> time, x, y;     // earliest break time, reference midpoint
  std::vector<std::vector<int>> adj;  // sorted neighbour vertices
  int size() const { return static_cast<int>(spring.size()); }
  double weight(int u, int v) const { return std::hypot(x[u] - x[v], y[u] - y[v]); }
};

Graph crack_graph(const TriMesh& mesh, const Lattice& lat, const std::vector<BreakEvent>& events) {
  const int m = lat.n_springs();
  std::vector<double> first(m, inf);
  for (const auto& e : events) {
    LSMA_REQUIRE(e.spring >= 0 && e.spring < m,
                 "crack analytics: break event of spring " + std::to_string(e.spring) +
                     ", the lattice has " + std::to_string(m) + " springs");
    first[e.spring] = std::min(first[e.spring], e.time);
  }
  Graph g;
  std::vector<int> vertex(m, -1);
  const auto& nx = lat.nodes.x0;
  const auto& ny = lat.nodes.y0;
  for (int s = 0; s < m; ++s) {
    if (first[s] == inf) continue;
    vertex[s] = g.size();
    g.spring.push_back(s);
    g.time.push_back(first[s]);
    g.x.push_back(0.5 * (nx[lat.springs.i[s]] + nx[lat.springs.j[s]]));
    g.y.push_back(0.5 * (ny[lat.springs.i[s]] + ny[lat.springs.j[s]]));
  }
  g.adj.resize(g.size());
  if (g.size() == 0) return g;
  const EdgeSprings edges(lat);
  for (int e = 0; e < mesh.n_tris(); ++e) {
    const auto& t = mesh.tri[e];
    int broken[3], nb = 0;
    for (int k = 0; k < 3; ++k) {
      const int s = edges.find(t[k], t[(k + 1) % 3]);
      LSMA_REQUIRE(s >= 0, "crack analytics: edge {" + std::to_string(t[k]) + ", " +
                               std::to_string(t[(k + 1) % 3]) + "} of triangle " +
                               std::to_string(e) + " is no spring of the lattice");
      if (vertex[s] >= 0) broken[nb++] = vertex[s];
    }
    for (int p = 0; p < nb; ++p)
      for (int q = p + 1; q < nb; ++q) {
        g.adj[broken[p]].push_back(broken[q]);
        g.adj[broken[q]].push_back(broken[p]);
      }
  }
  for (auto& a : g.adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return g;
}

double mean_spring_length(const Lattice& lat) {
  if (lat.n_springs() == 0) return 0;
  double sum = 0;
  for (int s = 0; s < lat.n_springs(); ++s) {
    const int a = lat.springs.i[s], b = lat.springs.j[s];
    sum += std::hypot(lat.nodes.x0[b] - lat.nodes.x0[a], lat.nodes.y0[b] - lat.nodes.y0[a]);
  }
  return sum / lat.n_springs();
}

/// Shortest-path tree from `root`: distances (inf outside the root's component) and parents
/// (-1 for the root and outside). Ties of distance go to the lower parent vertex.
void shortest_path_tree(const Graph& g, int root, std::vector<double>& dist,
                        std::vector<int>& parent) {
  dist.assign(g.size(), inf);
  parent.assign(g.size(), -1);
  std::vector<char> done(g.size(), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[root] = 0;
  queue.push({0.0, root});
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (done[u]) continue;
    done[u] = 1;
    for (int v : g.adj[u]) {
      if (done[v]) continue;
      const double nd = d + g.weight(u, v);
      if (nd < dist[v]) {
        dist[v] = nd;
        parent[v] = u;
        queue.push({nd, v});
      } else if (nd == dist[v] && u < parent[v]) {
        parent[v] = u;
      }
    }
  }
}

/// Prunes spurs shorter than `min_length` (header: Branches). `alive` and `nchild` describe
/// the pruned tree on return.
void prune_spurs(const Graph& g, int root, int keep, const std::vector<int>& parent,
                 double min_length, std::vector<char>& alive, std::vector<int>& nchild) {
  // Spur of a leaf: its length and the junction it hangs from; inf when it reaches the root
  // without one. Junction: degree >= 3, i.e. >= 2 children (the root counts the notch).
  const auto spur = [&](int leaf) {
    double len = 0;
    for (int u = leaf; u != root;) {
      const int p = parent[u];
      len += g.weight(u, p);
      if (nchild[p] >= 2) return std::make_pair(len, p);
      u = p;
    }
    return std::make_pair(inf, -1);
  };
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (int v = 0; v < g.size(); ++v)
    if (alive[v] && v != root && v != keep && nchild[v] == 0) {
      const double len = spur(v).first;
      if (len < min_length) queue.push({len, v});
    }
  // Spurs only grow as junctions are removed, so a stale (shorter) entry is re-queued.
  while (!queue.empty()) {
    const auto [len, leaf] = queue.top();
    queue.pop();
    if (!alive[leaf]) continue;
    const auto [now, junction] = spur(leaf);
    if (!(now < min_length)) continue;
    if (now > len) {
      queue.push({now, leaf});
      continue;
    }
    for (int u = leaf; u != junction; u = parent[u]) alive[u] = 0;
    --nchild[junction];
  }
}

}  // namespace

// The largest growth rate over a window w of a step function a(t) given by its steps
// (time, a) in increasing time (right-continuous, constant between steps), over windows
// inside [t0, t1]; `fallback` when the run is shorter than one window.
double max_window_speed(const std::vector<std::array<double, 2>>& h, double t0, double t1, double w,
                        double fallback) {
  if (h.empty()) return 0;
  if (t1 - t0 < w) return fallback;
  const double a0 = h.front()[1];
  const auto a_at = [&](double t) {
    const auto it = std::upper_bound(
        h.begin(), h.end(), t, [](double x, const std::array<double, 2>& s) { return x < s[0]; });
    return it == h.begin() ? a0 : (*std::prev(it))[1];
  };
  // a(t) - a(t - w) is constant between the times t_k and t_k + w: try each piece's start.
  double growth = 0;
  for (const auto& step : h) {
    if (step[0] - w >= t0) growth = std::max(growth, step[1] - a_at(step[0] - w));
    if (step[0] + w <= t1) growth = std::max(growth, a_at(step[0] + w) - step[1]);
  }
  return growth / w;
}

CrackAnalysis analyse_crack(const TriMesh& mesh, const Lattice& lat,
                            const std::vector<BreakEvent>& events, const CrackFrame& frame) {
  const Frame f = checked_frame(frame);
  CrackAnalysis r;
  r.mean_spring_length = mean_spring_length(lat);
  r.min_branch_length =
      frame.min_branch_length > 0 ? frame.min_branch_length : 3 * r.mean_spring_length;
  r.tip_tolerance = frame.tip_tolerance > 0 ? frame.tip_tolerance : 3 * r.mean_spring_length;

  const Graph g = crack_graph(mesh, lat, events);
  int root = -1;
  double best = inf;
  for (int v = 0; v < g.size(); ++v) {
    const double d = f.distance(g.x[v], g.y[v]);
    if (d <= r.tip_tolerance && d < best) {
      best = d;
      root = v;
    }
  }
  if (root < 0) {
    r.isolated_broken = g.size();
    return r;
  }
  r.root_spring = g.spring[root];

  std::vector<double> dist;
  std::vector<int> parent;
  shortest_path_tree(g, root, dist, parent);
  std::vector<char> alive(g.size(), 0);
  std::vector<int> nchild(g.size(), 0);
  int end = root;
  for (int v = 0; v < g.size(); ++v) {
    if (dist[v] == inf) continue;
    alive[v] = 1;
    r.crack_springs.push_back(g.spring[v]);
    if (parent[v] >= 0) ++nchild[parent[v]];
    if (dist[v] > dist[end]) end = v;
  }
  r.broken_in_crack = static_cast<int>(r.crack_springs.size());
  r.isolated_broken = g.size() - r.broken_in_crack;
  r.main_end_spring = g.spring[end];

  // Main path, root first.
  std::vector<int> main;
  for (int u = end; u >= 0; u = parent[u]) main.push_back(u);
  std::reverse(main.begin(), main.end());
  for (int u : main) r.main_path.push_back({g.x[u], g.y[u]});
  for (std::size_t k = 1; k < main.size(); ++k)
    r.main_path_length += g.weight(main[k - 1], main[k]);

  // Branches: prune, count the leaves, decompose the pruned tree.
  prune_spurs(g, root, end, parent, r.min_branch_length, alive, nchild);
  std::vector<int> leaves;
  for (int v = 0; v < g.size(); ++v)
    if (alive[v] && v != root && nchild[v] == 0) leaves.push_back(v);
  r.branches = static_cast<int>(leaves.size());
  std::sort(leaves.begin(), leaves.end(), [&](int a, int b) {
    if (a == end || b == end) return a == end && b != end;
    return dist[a] != dist[b] ? dist[a] > dist[b] : a < b;
  });
  std::vector<char> drawn(g.size(), 0);
  drawn[root] = 1;
  for (int leaf : leaves) {
    std::vector<int> path{leaf};
    while (!drawn[path.back()]) path.push_back(parent[path.back()]);
    Polyline line;
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      drawn[*it] = 1;
      line.push_back({g.x[*it], g.y[*it]});
    }
    r.branch_paths.push_back(std::move(line));
  }

  // Deviation.
  r.deviation_deg = f.angle_deg(g.x[end], g.y[end]);
  for (int u : main)
    if (f.distance(g.x[u], g.y[u]) >= r.min_branch_length) {
      const double a = f.angle_deg(g.x[u], g.y[u]);
      if (std::abs(a) > std::abs(r.max_deviation_deg)) r.max_deviation_deg = a;
    }

  // Tip history: the crack's springs by (time, spring id), equal times taken together.
  std::vector<int> order;
  for (int v = 0; v < g.size(); ++v)
    if (dist[v] != inf) order.push_back(v);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::tie(g.time[a], a) < std::tie(g.time[b], b); });
  TipStep tip{0, -1, 0, 0};
  for (std::size_t k = 0; k < order.size();) {
    const double t = g.time[order[k]];
    bool grew = false;
    for (; k < order.size() && g.time[order[k]] == t; ++k) {
      const int v = order[k];
      const double d = f.distance(g.x[v], g.y[v]);
      if (d > tip.a) {
        tip = {t, d, g.x[v], g.y[v]};
        grew = true;
      }
    }
    if (grew) r.tip_history.push_back(tip);
  }
  r.crack_length = tip.a;

  // Speeds over the steps of a(t) (right-continuous, constant between steps).
  const auto& h = r.tip_history;
  const double t0 = g.time[order.front()], t1 = g.time[order.back()], w = frame.speed_window;
  const double a0 = h.front().a;
  r.mean_tip_speed = t1 > t0 ? (r.crack_length - a0) / (t1 - t0) : 0;
  std::vector<std::array<double, 2>> front;
  for (const auto& step : h) front.push_back({step.time, step.a});
  r.max_front_speed = max_window_speed(front, t0, t1, w, r.mean_tip_speed);

  // The running tip of the main crack: it reaches the main path's k-th point once the path's
  // springs 0..k have all broken (a tip joined to the notch); its distance from the notch tip
  // is the largest over those points (like a(t), without the zig-zag of the arc length).
  std::vector<std::array<double, 2>> running;
  double reached = -std::numeric_limits<double>::infinity(), a_k = 0;
  for (std::size_t k = 0; k < main.size(); ++k) {
    a_k = std::max(a_k, f.distance(g.x[main[k]], g.y[main[k]]));
    reached = std::max(reached, g.time[main[k]]);
    if (!running.empty() && running.back()[0] == reached)
      running.back()[1] = a_k;
    else
      running.push_back({reached, a_k});
  }
  const double m0 = running.front()[0], m1 = running.back()[0];
  const double main_mean = m1 > m0 ? (running.back()[1] - running.front()[1]) / (m1 - m0) : 0;
  r.max_tip_speed = max_window_speed(running, m0, m1, w, main_mean);
  for (const auto& p : running) r.main_tip_history.push_back({p[0], p[1]});
  return r;
}

nlohmann::json CrackAnalysis::to_json() const {
  const auto points = [](const Polyline& p) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& q : p) j.push_back({q[0], q[1]});
    return j;
  };
  nlohmann::json branches_json = nlohmann::json::array(), history = nlohmann::json::array();
  for (const auto& b : branch_paths) branches_json.push_back(points(b));
  for (const auto& s : tip_history) history.push_back({s.time, s.a});
  return {{"deviation_deg", deviation_deg},
          {"max_deviation_deg", max_deviation_deg},
          {"branches", branches},
          {"max_tip_speed", max_tip_speed},
          {"max_front_speed", max_front_speed},
          {"mean_tip_speed", mean_tip_speed},
          {"crack_length", crack_length},
          {"main_path_length", main_path_length},
          {"broken_in_crack", broken_in_crack},
          {"isolated_broken", isolated_broken},
          {"main_path", points(main_path)},
          {"branch_paths", std::move(branches_json)},
          {"tip_history", std::move(history)},
          {"main_tip_history", main_tip_history},
          {"mean_spring_length", mean_spring_length},
          {"min_branch_length", min_branch_length}};
}

}  // namespace lsma
