#include "fzm/navigator/clutter.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <random>

#include "fzm/geometry/vec2.hpp"
#include "fzm/navigator/simloop.hpp"
#include "fzm/sim/simulation.hpp"

namespace fzm::navigator::clutter {

namespace {

// The shipped Robuter (scenarios/robuter/*.yaml): omni at 1.0 m/s^2; or the
// differential-drive model it had before issue 18 (0.5 m/s^2, 90 deg/s).
sim::RobotSpec robuter(const sim::Vec2 start, double heading, double radius, sim::Kinematics kinematics) {
  sim::RobotSpec r;
  r.id = "r1";
  r.start = {start.x, start.y, heading};
  r.radius_m = radius;
  r.height_m = 0.6;
  r.max_speed_mps = 0.6;
  r.kinematics = kinematics;
  if (kinematics == sim::Kinematics::kOmni) {
    r.max_accel_mps2 = 1.0;
    r.max_turn_rate_radps = 0.0;
  } else {
    r.max_accel_mps2 = 0.5;
    r.max_turn_rate_radps = std::numbers::pi / 2;
  }
  r.sensors.count = 16;
  r.sensors.max_range_m = 5.0;
  r.sensors.ring_radius_m = radius;  // the loader resolves "< 0: the footprint" the same way
  return r;
}

// Static bodies as the simulator builds them (walls cut at gateways, doors).
std::vector<sim::Body> static_bodies(const sim::Scenario& scenario) {
  sim::Scenario bare = scenario;
  bare.world.moving_obstacles.clear();
  bare.world.robots.clear();
  bare.goals.clear();
  sim::Simulation s(bare);
  std::vector<sim::Body> out;
  for (const sim::Body* b : s.model().bodies()) out.push_back(*b);
  return out;
}

double clearance_to(const std::vector<sim::Body>& bodies, sim::Vec2 p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : bodies) best = std::min(best, simloop::distance_to(b, p));
  return best;
}

}  // namespace

std::optional<double> shortest_path(const sim::Scenario& scenario, sim::Vec2 a, sim::Vec2 b, double radius_m,
                                    double cell_m) {
  const std::vector<sim::Body> bodies = static_bodies(scenario);
  double x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y), x1 = std::max(a.x, b.x), y1 = std::max(a.y, b.y);
  for (const auto& body : bodies) {
    const double e = body.shape.bounding_radius();
    x0 = std::min(x0, body.pose.x - e);
    y0 = std::min(y0, body.pose.y - e);
    x1 = std::max(x1, body.pose.x + e);
    y1 = std::max(y1, body.pose.y + e);
  }
  const int nx = static_cast<int>(std::ceil((x1 - x0) / cell_m)) + 1;
  const int ny = static_cast<int>(std::ceil((y1 - y0) / cell_m)) + 1;
  auto centre = [&](int i, int j) { return sim::Vec2{x0 + i * cell_m, y0 + j * cell_m}; };
  std::vector<unsigned char> free(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i)
      free[static_cast<std::size_t>(j * nx + i)] = clearance_to(bodies, centre(i, j)) > radius_m;
  }
  auto cell_of = [&](sim::Vec2 p) {
    return std::pair<int, int>{static_cast<int>(std::lround((p.x - x0) / cell_m)),
                               static_cast<int>(std::lround((p.y - y0) / cell_m))};
  };
  const auto [ai, aj] = cell_of(a);
  const auto [bi, bj] = cell_of(b);
  auto index = [&](int i, int j) { return static_cast<std::size_t>(j * nx + i); };
  if (!free[index(ai, aj)] || !free[index(bi, bj)]) return std::nullopt;
  // Dijkstra, 8-connected.
  std::vector<double> dist(free.size(), std::numeric_limits<double>::infinity());
  std::vector<int> parent(free.size(), -1);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[index(ai, aj)] = 0.0;
  open.push({0.0, index(ai, aj)});
  const std::size_t goal = index(bi, bj);
  while (!open.empty()) {
    const auto [d, u] = open.top();
    open.pop();
    if (d > dist[u]) continue;
    if (u == goal) break;
    const int ui = static_cast<int>(u % static_cast<std::size_t>(nx)),
              uj = static_cast<int>(u / static_cast<std::size_t>(nx));
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int vi = ui + di, vj = uj + dj;
        if (vi < 0 || vj < 0 || vi >= nx || vj >= ny || !free[index(vi, vj)]) continue;
        const double nd = d + cell_m * ((di && dj) ? std::numbers::sqrt2 : 1.0);
        if (nd < dist[index(vi, vj)]) {
          dist[index(vi, vj)] = nd;
          parent[index(vi, vj)] = static_cast<int>(u);
          open.push({nd, index(vi, vj)});
        }
      }
    }
  }
  if (!std::isfinite(dist[goal])) return std::nullopt;
  std::vector<sim::Vec2> path;
  for (int u = static_cast<int>(goal); u >= 0; u = parent[static_cast<std::size_t>(u)]) {
    path.push_back(centre(u % nx, u / nx));
  }
  std::reverse(path.begin(), path.end());
  path.front() = a;
  path.back() = b;
  // Line-of-sight shortening: from each kept point, jump to the farthest
  // visible one (segments sampled at a quarter cell).
  auto visible = [&](sim::Vec2 p, sim::Vec2 q) {
    const double len = geometry::norm(q - p);
    const int n = std::max(1, static_cast<int>(std::ceil(len / (cell_m / 4))));
    for (int k = 0; k <= n; ++k) {
      if (clearance_to(bodies, p + (q - p) * (static_cast<double>(k) / n)) <= radius_m) return false;
    }
    return true;
  };
  double length = 0.0;
  std::size_t at = 0;
  while (at + 1 < path.size()) {
    std::size_t lo = at + 1, hi = path.size() - 1, best = at + 1;
    // Visibility along a grid path is not monotone in general; a binary
    // search is a heuristic shortcut, the result stays a valid path.
    while (lo <= hi) {
      const std::size_t mid = (lo + hi) / 2;
      if (visible(path[at], path[mid])) {
        best = mid;
        lo = mid + 1;
      } else {
        hi = mid - 1;
      }
    }
    length += geometry::norm(path[best] - path[at]);
    at = best;
  }
  return length;
}

Room make_room(const RoomSpec& spec, std::uint64_t seed) {
  Room room;
  room.seed = seed;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  std::uniform_real_distribution<double> ux(0.0, spec.width_m), uy(0.0, spec.height_m), unit(0.0, 1.0),
      angle(-std::numbers::pi, std::numbers::pi);
  for (room.attempts = 1; room.attempts <= 50; ++room.attempts) {
    sim::Scenario sc;
    sc.name = "clutter_" + std::to_string(seed);
    sc.world.name = sc.name;
    sc.world.resolution_m = 0.05;
    const double w = spec.width_m, h = spec.height_m;
    sc.world.walls = {{"south", {0, 0}, {w, 0}, 0.1, 1.0},
                      {"north", {0, h}, {w, h}, 0.1, 1.0},
                      {"west", {0, 0}, {0, h}, 0.1, 1.0},
                      {"east", {w, 0}, {w, h}, 0.1, 1.0}};
    // Start and goal first, far enough apart, away from the walls.
    sim::Vec2 start, goal;
    do {
      start = {0.8 + unit(rng) * (w - 1.6), 0.8 + unit(rng) * (h - 1.6)};
      goal = {0.8 + unit(rng) * (w - 1.6), 0.8 + unit(rng) * (h - 1.6)};
    } while (geometry::norm(goal - start) < spec.start_goal_min_m);
    // Obstacles until the density is reached, none covering start or goal.
    double covered = 0.0;
    int guard = 0;
    while (covered < spec.density * w * h && guard++ < 10000) {
      sim::Obstacle o;
      o.id = "o" + std::to_string(sc.world.obstacles.size());
      o.shape.height_m = 0.8;
      double area;
      if (unit(rng) < 0.5) {
        o.shape.kind = sim::ShapeKind::kBox;
        o.shape.size_x_m = 0.3 + 0.7 * unit(rng);
        o.shape.size_y_m = 0.3 + 0.7 * unit(rng);
        area = o.shape.size_x_m * o.shape.size_y_m;
      } else {
        o.shape.kind = sim::ShapeKind::kCylinder;
        o.shape.radius_m = 0.15 + 0.3 * unit(rng);
        area = std::numbers::pi * o.shape.radius_m * o.shape.radius_m;
      }
      o.pose = {ux(rng), uy(rng), angle(rng)};
      sim::Body b;
      b.shape = o.shape;
      b.pose = o.pose;
      if (simloop::distance_to(b, start) < spec.free_radius_m ||
          simloop::distance_to(b, goal) < spec.free_radius_m) {
        continue;
      }
      covered += area;
      sc.world.obstacles.push_back(o);
    }
    for (int m = 0; m < spec.moving; ++m) {
      sim::MovingObstacle mo;
      mo.id = "m" + std::to_string(m);
      mo.shape.kind = sim::ShapeKind::kCylinder;
      mo.shape.radius_m = 0.25;
      mo.shape.height_m = 0.8;
      // Back and forth across the room, through the middle third.
      const bool vertical = unit(rng) < 0.5;
      const double c = (vertical ? w : h) * (1.0 / 3 + unit(rng) / 3);
      mo.path = vertical ? std::vector<sim::Vec2>{{c, 0.6}, {c, h - 0.6}}
                         : std::vector<sim::Vec2>{{0.6, c}, {w - 0.6, c}};
      mo.loop = true;
      mo.speed_mps = 0.2 + 0.2 * unit(rng);
      mo.start_delay_s = 2.0 * unit(rng);
      sc.world.moving_obstacles.push_back(mo);
    }
    const auto shortest = shortest_path(sc, start, goal, spec.robot_radius_m + 0.05);
    if (!shortest) continue;
    const double heading = angle(rng);
    sc.world.robots = {robuter(start, heading, spec.robot_radius_m, spec.kinematics)};
    sc.clock.dt_s = 0.05;
    sim::RobotGoal g;
    g.robot_id = "r1";
    g.position = goal;
    g.tolerance_m = 0.3;
    g.max_speed_mps = 0.6;
    sc.goals = {g};
    sc.wait_robots = {"r1"};
    // Generous: four times the reference path at a third of top speed, plus a minute.
    sc.end.step_limit = static_cast<std::uint64_t>((4.0 * *shortest / 0.2 + 60.0) / sc.clock.dt_s);
    room.scenario = std::move(sc);
    room.shortest_m = *shortest;
    return room;
  }
  throw std::runtime_error("clutter: no layout with a path for seed " + std::to_string(seed));
}

}  // namespace fzm::navigator::clutter
