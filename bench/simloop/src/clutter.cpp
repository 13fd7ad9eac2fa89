#include "fzm/navigator/clutter.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <random>
#include <stdexcept>

#include "fzm/geometry/polygon.hpp"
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

std::optional<std::vector<sim::Vec2>> shortest_route(const sim::Scenario& scenario, sim::Vec2 a, sim::Vec2 b,
                                                     double radius_m, double cell_m) {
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
  std::vector<sim::Vec2> route{path.front()};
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
    route.push_back(path[best]);
    at = best;
  }
  return route;
}

std::optional<double> shortest_path(const sim::Scenario& scenario, sim::Vec2 a, sim::Vec2 b, double radius_m,
                                    double cell_m) {
  const auto route = shortest_route(scenario, a, b, radius_m, cell_m);
  if (!route) return std::nullopt;
  double length = 0.0;
  for (std::size_t i = 1; i < route->size(); ++i) length += geometry::norm((*route)[i] - (*route)[i - 1]);
  return length;
}

namespace {

constexpr double kWalkerRadius_m = 0.25;

sim::Scenario bare_room(const std::string& name, double w, double h) {
  sim::Scenario sc;
  sc.name = name;
  sc.world.name = sc.name;
  sc.world.resolution_m = 0.05;
  sc.world.walls = {{"south", {0, 0}, {w, 0}, 0.1, 1.0},
                    {"north", {0, h}, {w, h}, 0.1, 1.0},
                    {"west", {0, 0}, {0, h}, 0.1, 1.0},
                    {"east", {w, 0}, {w, h}, 0.1, 1.0}};
  return sc;
}

// The robot, its goal and the time limit: generous, four times the
// reference path at a third of top speed, plus a minute (plus `extra_s`).
void finish(sim::Scenario& sc, sim::Vec2 start, double heading, sim::Vec2 goal, double shortest_m,
            double robot_radius_m, sim::Kinematics kinematics, double extra_s = 0.0) {
  sc.world.robots = {robuter(start, heading, robot_radius_m, kinematics)};
  sc.clock.dt_s = 0.05;
  sim::RobotGoal g;
  g.robot_id = "r1";
  g.position = goal;
  g.tolerance_m = 0.3;
  g.max_speed_mps = 0.6;
  sc.goals = {g};
  sc.wait_robots = {"r1"};
  sc.end.step_limit = static_cast<std::uint64_t>((4.0 * shortest_m / 0.2 + 60.0 + extra_s) / sc.clock.dt_s);
}

sim::Vec2 clamp_into(sim::Vec2 p, double w, double h, double margin) {
  return {std::clamp(p.x, margin, w - margin), std::clamp(p.y, margin, h - margin)};
}

// Walkers whose routes meet the robot's: the first crosses the straight
// line from start to goal, the second walks it the other way (head-on), and
// so on in turn. Each route is planned among the static bodies (so the
// walker need not push through boxes) and walked there and back, looping.
// False when no route could be planned.
bool add_walkers(sim::Scenario& sc, const RoomSpec& spec, sim::Vec2 start, sim::Vec2 goal,
                 std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double w = spec.width_m, h = spec.height_m;
  const sim::Vec2 along = (goal - start) * (1.0 / geometry::norm(goal - start));
  const sim::Vec2 across{-along.y, along.x};
  for (int m = 0; m < spec.moving; ++m) {
    std::optional<std::vector<sim::Vec2>> route;
    for (int tries = 0; tries < 20 && !route; ++tries) {
      sim::Vec2 a, b;
      if (m % 2 == 0) {
        const sim::Vec2 c = start + (goal - start) * (0.3 + 0.4 * unit(rng));
        a = clamp_into(c + across * (2.5 + 1.5 * unit(rng)), w, h, 0.6);
        b = clamp_into(c - across * (2.5 + 1.5 * unit(rng)), w, h, 0.6);
      } else {
        const sim::Vec2 side = across * (0.6 * (unit(rng) - 0.5));
        a = clamp_into(goal + along * 1.0 + side, w, h, 0.6);
        b = clamp_into(start - along * 1.0 - side, w, h, 0.6);
      }
      route = shortest_route(sc, a, b, kWalkerRadius_m + 0.05, 0.1);  // a walker needs no finer route
      if (route && route->size() < 2) route.reset();
    }
    if (!route) return false;
    sim::MovingObstacle mo;
    mo.id = "m" + std::to_string(m);
    mo.behavior = spec.mover_behavior;
    mo.shape.kind = sim::ShapeKind::kCylinder;
    mo.shape.radius_m = kWalkerRadius_m;
    mo.shape.height_m = 1.7;
    mo.path = *route;
    // There and back: the way back through the same interior waypoints.
    for (std::size_t i = route->size() - 1; i-- > 1;) mo.path.push_back((*route)[i]);
    mo.loop = true;
    mo.speed_mps = 0.5 + 0.5 * unit(rng);
    mo.start_delay_s = 3.0 * unit(rng);
    sc.world.moving_obstacles.push_back(mo);
  }
  return true;
}

}  // namespace

Room make_room(const RoomSpec& spec, std::uint64_t seed) {
  Room room;
  room.seed = seed;
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 12345);
  std::uniform_real_distribution<double> ux(0.0, spec.width_m), uy(0.0, spec.height_m), unit(0.0, 1.0),
      angle(-std::numbers::pi, std::numbers::pi);
  for (room.attempts = 1; room.attempts <= 50; ++room.attempts) {
    const double w = spec.width_m, h = spec.height_m;
    sim::Scenario sc = bare_room("clutter_" + std::to_string(seed), w, h);
    // The doorway: a wall across the room at mid-width with one door; start
    // on its west side, goal on its east side.
    sim::Vec2 door{w / 2, 0.0};
    constexpr double kDoor_m = 1.2;
    if (spec.doorway) {
      door.y = 2.0 + unit(rng) * (h - 4.0);
      sc.world.walls.push_back({"divider_south", {w / 2, 0}, {w / 2, door.y - kDoor_m / 2}, 0.1, 1.0});
      sc.world.walls.push_back({"divider_north", {w / 2, door.y + kDoor_m / 2}, {w / 2, h}, 0.1, 1.0});
    }
    // Start and goal first, far enough apart, away from the walls.
    sim::Vec2 start, goal;
    if (spec.doorway) {
      // Near the door on either side, off the stopper's line: what is
      // measured is the wait for the walker, not the search for the door
      // (in the hierarchy the planner routes the robot through it).
      start = {w / 2 - 2.0 - unit(rng), door.y + 0.4 * (unit(rng) - 0.5)};
      goal = {w / 2 + 2.0 + unit(rng), door.y + 0.8 * (unit(rng) - 0.5)};
    } else {
      do {
        start = {0.8 + unit(rng) * (w - 1.6), 0.8 + unit(rng) * (h - 1.6)};
        goal = {0.8 + unit(rng) * (w - 1.6), 0.8 + unit(rng) * (h - 1.6)};
      } while (geometry::norm(goal - start) < spec.start_goal_min_m);
    }
    // The stopper's path: from along the wall on one side into the door,
    // then out along the wall on the other side (and back).
    const double turn = unit(rng) < 0.5 ? -1.0 : 1.0;
    const sim::Vec2 stop_a{w / 2 - 1.0, door.y + turn * 2.5}, stop_b{w / 2 + 1.0, door.y - turn * 2.5};
    // Obstacles until the density is reached, none covering start or goal
    // (nor the door and the stopper's path).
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
      if (spec.doorway &&
          (simloop::distance_to(b, door) < 1.2 ||
           geometry::distance_to_segment(o.pose.position(), stop_a, door) < b.shape.bounding_radius() + 0.6 ||
           geometry::distance_to_segment(o.pose.position(), door, stop_b) < b.shape.bounding_radius() + 0.6 ||
           geometry::distance_to_segment(o.pose.position(), start, goal) < b.shape.bounding_radius() + 0.6)) {
        continue;  // the door, the stopper's legs and the straight way through kept clear
      }
      covered += area;
      sc.world.obstacles.push_back(o);
    }
    if (spec.doorway) {
      // It walks into the door, stands there 5-10 s, walks on; and back.
      sim::MovingObstacle mo;
      mo.id = "stopper";
      mo.shape.kind = sim::ShapeKind::kCylinder;
      mo.shape.radius_m = kWalkerRadius_m;
      mo.shape.height_m = 1.7;
      const double stand = 5.0 + 5.0 * unit(rng);
      mo.path = {stop_a, door, stop_b, door};
      mo.dwell_s = {0.0, stand, 0.0, stand};
      mo.loop = true;
      mo.speed_mps = 0.5;
      mo.start_delay_s = 4.0 * unit(rng);
      sc.world.moving_obstacles.push_back(mo);
    } else if (spec.mover_behavior == sim::MoverBehavior::kScripted) {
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
    } else if (!add_walkers(sc, spec, start, goal, rng)) {
      continue;
    }
    const auto shortest = shortest_path(sc, start, goal, spec.robot_radius_m + 0.05);
    if (!shortest) continue;
    const double heading = angle(rng);
    // A doorway run may wait out the stopper's standing, twice.
    finish(sc, start, heading, goal, *shortest, spec.robot_radius_m, spec.kinematics,
           spec.doorway ? 20.0 : 0.0);
    room.scenario = std::move(sc);
    room.shortest_m = *shortest;
    return room;
  }
  throw std::runtime_error("clutter: no layout with a path for seed " + std::to_string(seed));
}

Room make_hall(const HallSpec& spec, std::uint64_t seed) {
  Room room;
  room.seed = seed;
  room.attempts = 1;
  std::mt19937_64 rng(seed * 0xD1B54A32D192ED03ull + 777);
  std::uniform_real_distribution<double> unit(0.0, 1.0), angle(-std::numbers::pi, std::numbers::pi);
  const double w = spec.width_m, h = spec.height_m;
  sim::Scenario sc = bare_room("hall_" + std::to_string(seed), w, h);
  sim::Vec2 start, goal;
  do {
    start = {0.8 + unit(rng) * (w - 1.6), 0.8 + unit(rng) * (h - 1.6)};
    goal = {0.8 + unit(rng) * (w - 1.6), 0.8 + unit(rng) * (h - 1.6)};
  } while (geometry::norm(goal - start) < spec.start_goal_min_m);
  std::vector<sim::Vec2> centres;
  for (int guard = 0; static_cast<int>(centres.size()) < spec.obstacles && guard < 100000; ++guard) {
    const sim::Vec2 c{0.3 + unit(rng) * (w - 0.6), 0.3 + unit(rng) * (h - 0.6)};
    const double across = spec.size_min_m + (spec.size_max_m - spec.size_min_m) * unit(rng);
    const double pick = unit(rng);
    const double turn = angle(rng);
    if (std::any_of(centres.begin(), centres.end(),
                    [&](sim::Vec2 o) { return geometry::norm(o - c) < spec.spacing_m; })) {
      continue;
    }
    sim::Obstacle o;
    o.id = "o" + std::to_string(centres.size());
    o.shape.height_m = 0.8;
    o.pose = {c.x, c.y, turn};
    if (pick < 1.0 / 3) {
      o.shape.kind = sim::ShapeKind::kBox;  // a thin one now and then: sides across and a third to all of it
      o.shape.size_x_m = across;
      o.shape.size_y_m = across * (1.0 / 3 + 2.0 / 3 * unit(rng));
    } else if (pick < 2.0 / 3) {
      o.shape.kind = sim::ShapeKind::kCylinder;
      o.shape.radius_m = across / 2;
    } else {
      // A sharp triangle inscribed in a circle of diameter `across`: three
      // angles apart by 60-150 degrees, counter-clockwise.
      o.shape.kind = sim::ShapeKind::kPolygon;
      const double r = across / 2;
      // Gaps between the corners, in degrees: each 60-150, the last what is left.
      const double g1 = 60.0 + 90.0 * unit(rng);
      const double g2 = 60.0 + (std::min(150.0, 300.0 - g1) - 60.0) * unit(rng);
      const double a1 = g1 * std::numbers::pi / 180.0, a2 = (g1 + g2) * std::numbers::pi / 180.0;
      o.shape.polygon = {
          {r, 0.0}, {r * std::cos(a1), r * std::sin(a1)}, {r * std::cos(a2), r * std::sin(a2)}};
    }
    sim::Body b;
    b.shape = o.shape;
    b.pose = o.pose;
    if (simloop::distance_to(b, start) < spec.free_radius_m ||
        simloop::distance_to(b, goal) < spec.free_radius_m)
      continue;
    centres.push_back(c);
    sc.world.obstacles.push_back(o);
  }
  // Unreachable goals are kept (the reference planner's verdict is part of
  // the result); their time limit is that of a direct route.
  const auto shortest = shortest_path(sc, start, goal, spec.robot_radius_m + 0.05);
  room.reachable = shortest.has_value();
  room.shortest_m = shortest.value_or(geometry::norm(goal - start));
  finish(sc, start, angle(rng), goal, room.shortest_m, spec.robot_radius_m, spec.kinematics);
  room.scenario = std::move(sc);
  return room;
}

}  // namespace fzm::navigator::clutter
