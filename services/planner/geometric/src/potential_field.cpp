#include "fzm/planner/potential_field.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <stdexcept>

#include "fzm/geometry/polygon.hpp"

namespace fzm::planner {

namespace {

constexpr double kOnEdgeTolerance = 0.25;  // as the map loader's gateway check
constexpr int kMaxEscapes = 200;

// Signed distance from p to an obstacle's boundary and the outward unit vector.
Clearance obstacle_clearance(const Obstacle& o, Vec2 p) {
  if (o.shape == Obstacle::Shape::kCircle) {
    const Vec2 d = p - o.pose.position();
    const double n = norm(d);
    return {n - o.radius, n > 1e-12 ? (1.0 / n) * d : Vec2{1.0, 0.0}};
  }
  const Vec2 q = apply(inverse(o.pose), p);  // in the box's own frame
  const double hx = 0.5 * o.size.x;
  const double hy = 0.5 * o.size.y;
  const double dx = std::abs(q.x) - hx;
  const double dy = std::abs(q.y) - hy;
  const double sx = q.x >= 0 ? 1.0 : -1.0;
  const double sy = q.y >= 0 ? 1.0 : -1.0;
  Vec2 local;
  double d = 0.0;
  if (dx > 0.0 || dy > 0.0) {
    const Vec2 out{sx * std::max(dx, 0.0), sy * std::max(dy, 0.0)};
    d = norm(out);
    local = (1.0 / d) * out;
  } else if (dx > dy) {
    d = dx;
    local = {sx, 0.0};
  } else {
    d = dy;
    local = {0.0, sy};
  }
  const Pose2 rot{0.0, 0.0, o.pose.theta};
  return {d, apply(rot, local)};
}

Clearance segment_clearance(const Segment& s, Vec2 p) {
  const Vec2 c = closest_on_segment(p, s.a, s.b);
  const Vec2 d = p - c;
  const double n = norm(d);
  return {n, n > 1e-12 ? (1.0 / n) * d : Vec2{0.0, 0.0}};
}

// The wavefront grid over the sector's free cells (centres farther than the
// robot's radius from every wall and obstacle), built on the first escape.
class Wavefront {
 public:
  Wavefront(const LocalMap& map, Vec2 target, const PotentialFieldParams& params) : res_(params.grid_m) {
    Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
    Vec2 hi{-lo.x, -lo.y};
    for (const Vec2 v : map.outline) {
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    }
    origin_ = lo;
    nx_ = static_cast<int>(std::ceil((hi.x - lo.x) / res_));
    ny_ = static_cast<int>(std::ceil((hi.y - lo.y) / res_));
    free_.assign(static_cast<std::size_t>(nx_ * ny_), false);
    for (int j = 0; j < ny_; ++j) {
      for (int i = 0; i < nx_; ++i) {
        const Vec2 c = centre(i, j);
        free_[index(i, j)] =
            point_in_polygon(c, map.outline) && clearance(map, c).distance_m > params.robot_radius_m;
      }
    }
    wave_.assign(free_.size(), -1);
    const auto [ti, tj] = cell(target);
    if (!inside(ti, tj)) return;
    free_[index(ti, tj)] = true;  // the target may sit closer to a wall than the radius
    std::deque<std::pair<int, int>> open{{ti, tj}};
    wave_[index(ti, tj)] = 0;
    while (!open.empty()) {
      const auto [i, j] = open.front();
      open.pop_front();
      for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int a = i + di;
        const int b = j + dj;
        if (inside(a, b) && free_[index(a, b)] && wave_[index(a, b)] < 0) {
          wave_[index(a, b)] = wave_[index(i, j)] + 1;
          open.emplace_back(a, b);
        }
      }
    }
  }

  /// Follows the wavefront downhill from p until the grid distance left is
  /// at most `until_m`; appends the cell centres to `path`. False when p's
  /// cell has no way to the target.
  bool descend(Vec2 p, double until_m, std::vector<Vec2>& path) const {
    auto [i, j] = nearest_reached(p);
    if (i < 0) return false;
    while (wave_[index(i, j)] > 0 && wave_[index(i, j)] * res_ > until_m) {
      int bi = i;
      int bj = j;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di;
          const int b = j + dj;
          if (!inside(a, b) || wave_[index(a, b)] < 0) continue;
          // Diagonal moves only between two free side cells, so no corner is cut.
          if (di != 0 && dj != 0 && (wave_[index(i + di, j)] < 0 || wave_[index(i, j + dj)] < 0)) continue;
          if (wave_[index(a, b)] < wave_[index(bi, bj)]) {
            bi = a;
            bj = b;
          }
        }
      }
      if (bi == i && bj == j) break;
      i = bi;
      j = bj;
      path.push_back(centre(i, j));
    }
    return true;
  }

 private:
  Vec2 centre(int i, int j) const { return {origin_.x + (i + 0.5) * res_, origin_.y + (j + 0.5) * res_}; }
  std::pair<int, int> cell(Vec2 p) const {
    return {static_cast<int>(std::floor((p.x - origin_.x) / res_)),
            static_cast<int>(std::floor((p.y - origin_.y) / res_))};
  }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < nx_ && j < ny_; }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j * nx_ + i); }
  // p's own cell if the wave reached it, else the nearest reached cell within 0.5 m.
  std::pair<int, int> nearest_reached(Vec2 p) const {
    const auto [ci, cj] = cell(p);
    const int r = static_cast<int>(std::ceil(0.5 / res_));
    std::pair<int, int> best{-1, -1};
    double best_d = std::numeric_limits<double>::max();
    for (int j = cj - r; j <= cj + r; ++j) {
      for (int i = ci - r; i <= ci + r; ++i) {
        if (!inside(i, j) || wave_[index(i, j)] < 0) continue;
        const double d = distance(centre(i, j), p);
        if (d < best_d) {
          best_d = d;
          best = {i, j};
        }
      }
    }
    return best;
  }

  double res_;
  Vec2 origin_;
  int nx_ = 0;
  int ny_ = 0;
  std::vector<bool> free_;
  std::vector<int> wave_;
};

}  // namespace

LocalMap local_map(const TopologicalMap& map, std::size_t sector) {
  const Sector& s = map.sectors().at(sector);
  LocalMap out;
  out.outline = s.outline;
  out.obstacles = s.obstacles;
  for (std::size_t e = 0; e < s.outline.size(); ++e) {
    const Vec2 a = s.outline[e];
    const Vec2 b = s.outline[(e + 1) % s.outline.size()];
    const double len = distance(a, b);
    if (len <= 0.0) continue;
    const Vec2 dir = (1.0 / len) * (b - a);
    std::vector<std::pair<double, double>> gaps;  // along the edge, metres from a
    for (const std::size_t g : s.gateways) {
      const Gateway& gw = map.gateways()[g];
      const Vec2 c = gw.sides[static_cast<std::size_t>(*gw.side_in(sector))].pose.position();
      if (distance_to_segment(c, a, b) > kOnEdgeTolerance) continue;
      const double t = dot(c - a, dir);
      gaps.emplace_back(t - 0.5 * gw.width_m, t + 0.5 * gw.width_m);
    }
    std::sort(gaps.begin(), gaps.end());
    double from = 0.0;
    for (const auto& [g0, g1] : gaps) {
      if (g0 > from) out.walls.push_back({a + from * dir, a + std::min(g0, len) * dir});
      from = std::max(from, g1);
    }
    if (from < len) out.walls.push_back({a + from * dir, b});
  }
  return out;
}

Clearance clearance(const LocalMap& map, Vec2 p) {
  Clearance best{std::numeric_limits<double>::infinity(), {0.0, 0.0}};
  for (const Segment& s : map.walls) {
    const Clearance c = segment_clearance(s, p);
    if (c.distance_m < best.distance_m) best = c;
  }
  for (const Obstacle& o : map.obstacles) {
    const Clearance c = obstacle_clearance(o, p);
    if (c.distance_m < best.distance_m) best = c;
  }
  return best;
}

SubgoalPlan plan_subgoals(const LocalMap& map, Vec2 start, Vec2 target, const PotentialFieldParams& params) {
  if (!(params.attraction > 0) || !(params.repulsion >= 0) || !(params.influence_m > 0) ||
      !(params.step_m > 0) || !(params.subgoal_spacing_m > 0) || !(params.goal_tolerance_m > 0) ||
      !(params.grid_m > 0) || params.stall_steps <= 0 || params.max_steps <= 0 ||
      !(params.robot_radius_m >= 0)) {
    throw std::invalid_argument("PotentialFieldParams: gains, distances and step counts must be positive");
  }
  SubgoalPlan out;
  out.path.push_back(start);
  Vec2 p = start;
  double best = distance(p, target);
  int last_progress = 0;
  std::optional<Wavefront> wave;

  for (int step = 0; step < params.max_steps; ++step) {
    const double to_go = distance(p, target);
    if (to_go <= params.goal_tolerance_m) {
      out.reached = true;
      break;
    }
    if (to_go < best - params.stall_progress_m) {
      best = to_go;
      last_progress = step;
    }
    if (step - last_progress > params.stall_steps) {
      // A local minimum (or an oscillation): follow the grid wavefront until
      // the way left is shorter than the straight distance from the minimum,
      // so the descent cannot slide back into the same basin.
      if (out.escapes == kMaxEscapes) {
        out.reason = "too many local minima on the way";
        break;
      }
      if (!wave) wave.emplace(map, target, params);
      const std::size_t before = out.path.size();
      if (!wave->descend(p, to_go - params.stall_progress_m, out.path) || out.path.size() == before) {
        out.reason = "the target cannot be reached inside the sector from here";
        break;
      }
      ++out.escapes;
      p = out.path.back();
      best = distance(p, target);
      last_progress = step;
      continue;
    }
    // Attraction: a unit pull (conic potential), so the repulsion's reach does not depend on how far the
    // target is.
    Vec2 force = (params.attraction / to_go) * (target - p);
    auto repel = [&](const Clearance& c) {
      const double d = std::max(c.distance_m - params.robot_radius_m, 0.02);
      if (d >= params.influence_m) return;
      const double k = params.repulsion * (1.0 / d - 1.0 / params.influence_m) / (d * d);
      force = force + k * c.away;
    };
    for (const Segment& s : map.walls) repel(segment_clearance(s, p));
    for (const Obstacle& o : map.obstacles) repel(obstacle_clearance(o, p));
    const double f = norm(force);
    if (f < 1e-9) {
      last_progress = -params.stall_steps - 1;  // a saddle or minimum exactly: escape next step
      continue;
    }
    const double step_len = std::min(params.step_m, to_go);
    p = p + (step_len / f) * force;
    out.path.push_back(p);
  }
  if (!out.reached && out.reason.empty()) out.reason = "no arrival within max_steps";

  // Sub-goals every subgoal_spacing_m of path length, then the target.
  double since = 0.0;
  for (std::size_t i = 1; i < out.path.size(); ++i) {
    since += distance(out.path[i - 1], out.path[i]);
    if (since >= params.subgoal_spacing_m) {
      out.subgoals.push_back(out.path[i]);
      since = 0.0;
    }
  }
  if (out.reached) {
    out.path.push_back(target);
    out.subgoals.push_back(target);
  }
  return out;
}

}  // namespace fzm::planner
