#include "fzm/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fzm::sim {

const char* to_string(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kCylinder:
      return "cylinder";
    case ShapeKind::kPolygon:
      return "polygon";
  }
  return "?";
}

const char* to_string(Kinematics kinematics) {
  switch (kinematics) {
    case Kinematics::kUnicycle:
      return "unicycle";
    case Kinematics::kOmni:
      return "omni";
  }
  return "?";
}

std::optional<Kinematics> parse_kinematics(const std::string& text) {
  if (text == "unicycle") return Kinematics::kUnicycle;
  if (text == "omni") return Kinematics::kOmni;
  return std::nullopt;
}

const char* to_string(MoverBehavior behavior) {
  switch (behavior) {
    case MoverBehavior::kScripted:
      return "scripted";
    case MoverBehavior::kPedestrian:
      return "pedestrian";
    case MoverBehavior::kDistracted:
      return "distracted";
  }
  return "?";
}

std::optional<MoverBehavior> parse_mover_behavior(const std::string& text) {
  if (text == "scripted") return MoverBehavior::kScripted;
  if (text == "pedestrian") return MoverBehavior::kPedestrian;
  if (text == "distracted") return MoverBehavior::kDistracted;
  return std::nullopt;
}

double Shape::bounding_radius() const {
  switch (kind) {
    case ShapeKind::kBox:
      return 0.5 * std::hypot(size_x_m, size_y_m);
    case ShapeKind::kCylinder:
      return radius_m;
    case ShapeKind::kPolygon: {
      double r = 0.0;
      for (const auto& p : polygon) r = std::max(r, norm(p));
      return r;
    }
  }
  return 0.0;
}

std::vector<Vec2> Shape::outline(const Pose2& pose) const {
  std::vector<Vec2> out;
  if (kind == ShapeKind::kBox) {
    const double hx = 0.5 * size_x_m, hy = 0.5 * size_y_m;
    for (Vec2 c : {Vec2{-hx, -hy}, Vec2{hx, -hy}, Vec2{hx, hy}, Vec2{-hx, hy}}) out.push_back(pose.apply(c));
  } else if (kind == ShapeKind::kPolygon) {
    for (const auto& p : polygon) out.push_back(pose.apply(p));
  }
  return out;
}

double octree_top(const World& w) {
  double top = 0.0;
  for (const auto& r : w.robots) top = std::max(top, r.sensors.height_m + w.resolution_m);
  return top;
}

Bounds2 footprint_bounds(const Shape& shape, const Pose2& pose) {
  Bounds2 b;
  if (shape.kind == ShapeKind::kCylinder) {
    b.lo_x = pose.x - shape.radius_m, b.hi_x = pose.x + shape.radius_m;
    b.lo_y = pose.y - shape.radius_m, b.hi_y = pose.y + shape.radius_m;
    return b;
  }
  const auto outline = shape.outline(pose);
  if (outline.empty()) return {pose.x, pose.x, pose.y, pose.y};
  b.lo_x = b.hi_x = outline.front().x;
  b.lo_y = b.hi_y = outline.front().y;
  for (const auto& p : outline) {
    b.lo_x = std::min(b.lo_x, p.x), b.hi_x = std::max(b.hi_x, p.x);
    b.lo_y = std::min(b.lo_y, p.y), b.hi_y = std::max(b.hi_y, p.y);
  }
  return b;
}

double octree_reach_m(double resolution_m) {
  return 32767.0 * resolution_m;
}

bool within_octree_reach(const Shape& shape, const Pose2& pose, double resolution_m) {
  const Bounds2 b = footprint_bounds(shape, pose);
  const double reach = octree_reach_m(resolution_m);
  // Written so that NaN is outside.
  return b.lo_x > -reach && b.hi_x < reach && b.lo_y > -reach && b.hi_y < reach;
}

std::uint64_t octree_cost(const Shape& shape, const Pose2& pose, double resolution_m, double top_m) {
  constexpr auto kSaturated = std::numeric_limits<std::uint64_t>::max();
  const Bounds2 b = footprint_bounds(shape, pose);
  const double columns_x = std::floor(b.hi_x / resolution_m) - std::floor(b.lo_x / resolution_m) + 1.0;
  const double columns_y = std::floor(b.hi_y / resolution_m) - std::floor(b.lo_y / resolution_m) + 1.0;
  const double layers = top_m > 0.0 ? std::ceil(std::min(shape.height_m, top_m) / resolution_m) : 0.0;
  const double cost = columns_x * columns_y * (1.0 + layers);
  // Written so that NaN saturates too.
  if (!(cost < 1.8e19)) return kSaturated;
  return cost > 0.0 ? static_cast<std::uint64_t>(cost) : 0;
}

double MovingObstacle::cycle_length_m() const {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += norm(path[i] - path[i - 1]);
  if (loop && path.size() > 1) len += norm(path.front() - path.back());
  return len;
}

namespace {
// Arc length travelled at time t, and the segment it falls on.
struct PathPoint {
  Vec2 position;
  Vec2 velocity;
};
// With standing times: walk the legs by time (travel, then stand at the
// waypoint reached). Kept apart from the arc-length form below so that
// scripts without dwell times move exactly as they always have.
PathPoint locate_with_dwell(const MovingObstacle& o, double t) {
  const std::size_t n = o.path.size();
  const std::size_t segments = o.loop ? n : n - 1;
  double cycle = 0.0;
  for (std::size_t i = 0; i < segments; ++i) {
    cycle += norm(o.path[(i + 1) % n] - o.path[i]) / o.speed_mps + o.dwell_at((i + 1) % n);
  }
  double tau = t - o.start_delay_s;
  if (o.loop && cycle > 0.0) tau = std::fmod(tau, cycle);
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2 a = o.path[i], b = o.path[(i + 1) % n];
    const double len = norm(b - a);
    const double travel = len / o.speed_mps;
    if (tau < travel && len > 0.0) {
      const Vec2 u = (b - a) * (1.0 / len);
      return {a + u * (o.speed_mps * tau), u * o.speed_mps};
    }
    tau -= travel;
    if (tau < o.dwell_at((i + 1) % n)) return {b, {0.0, 0.0}};
    tau -= o.dwell_at((i + 1) % n);
  }
  return {o.path.back(), {0.0, 0.0}};
}

PathPoint locate(const MovingObstacle& o, double t) {
  const double total = o.cycle_length_m();
  if (o.path.size() < 2 || total <= 0.0 || o.speed_mps <= 0.0 || t <= o.start_delay_s) {
    return {o.path.front(), {0.0, 0.0}};
  }
  if (std::any_of(o.dwell_s.begin(), o.dwell_s.end(), [](double d) { return d > 0.0; })) {
    return locate_with_dwell(o, t);
  }
  double s = (t - o.start_delay_s) * o.speed_mps;
  if (o.loop) {
    s = std::fmod(s, total);
  } else if (s >= total) {
    return {o.path.back(), {0.0, 0.0}};
  }
  const std::size_t n = o.path.size();
  const std::size_t segments = o.loop ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2 a = o.path[i], b = o.path[(i + 1) % n];
    const double len = norm(b - a);
    if (s <= len || i + 1 == segments) {
      if (len <= 0.0) continue;
      const Vec2 u = (b - a) * (1.0 / len);
      return {a + u * std::min(s, len), u * o.speed_mps};
    }
    s -= len;
  }
  return {o.path.back(), {0.0, 0.0}};
}
}  // namespace

Vec2 MovingObstacle::position_at(double t_s) const {
  return locate(*this, t_s).position;
}
Vec2 MovingObstacle::velocity_at(double t_s) const {
  return locate(*this, t_s).velocity;
}

template <class T>
static const T* find_by_id(const std::vector<T>& v, const std::string& id) {
  auto it = std::find_if(v.begin(), v.end(), [&](const T& x) { return x.id == id; });
  return it == v.end() ? nullptr : &*it;
}
const RobotSpec* World::find_robot(const std::string& id) const {
  return find_by_id(robots, id);
}
const ArmSpec* World::find_arm(const std::string& id) const {
  return find_by_id(arms, id);
}
const Gateway* World::find_gateway(const std::string& id) const {
  return find_by_id(gateways, id);
}
const Place* World::find_place(const std::string& id) const {
  return find_by_id(places, id);
}

std::vector<Wall> cut_gateways(const std::vector<Wall>& walls, const std::vector<Gateway>& gateways) {
  std::vector<Wall> out;
  for (const auto& wall : walls) {
    const Vec2 d = wall.to - wall.from;
    const double len = norm(d);
    const Vec2 u = d * (1.0 / len);
    // Gaps as intervals of arc length along the wall.
    std::vector<std::pair<double, double>> gaps;
    for (const auto& g : gateways) {
      const Vec2 gu{std::cos(g.wall_direction), std::sin(g.wall_direction)};
      if (std::abs(cross(u, gu)) > 1e-6) continue;  // not along this wall
      const Vec2 rel = g.centre - wall.from;
      if (std::abs(cross(u, rel)) > 0.5 * wall.thickness_m + 1e-9) continue;  // not on its line
      const double s = dot(rel, u);
      const double a = s - 0.5 * g.width_m, b = s + 0.5 * g.width_m;
      if (b <= 0.0 || a >= len) continue;
      gaps.emplace_back(std::max(0.0, a), std::min(len, b));
    }
    std::sort(gaps.begin(), gaps.end());
    double s = 0.0;
    int piece = 0;
    auto emit = [&](double a, double b) {
      if (b - a < 1e-9) return;
      Wall w = wall;
      w.from = wall.from + u * a;
      w.to = wall.from + u * b;
      if (!gaps.empty()) w.id = wall.id + "." + std::to_string(piece++);
      out.push_back(w);
    };
    for (const auto& [a, b] : gaps) {
      emit(s, a);
      s = std::max(s, b);
    }
    emit(s, len);
  }
  return out;
}

std::optional<std::string> check_shape(const Shape& s) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(s.height_m)) return "height must be > 0";
  switch (s.kind) {
    case ShapeKind::kBox:
      if (!positive(s.size_x_m) || !positive(s.size_y_m)) return "box sides must be > 0";
      break;
    case ShapeKind::kCylinder:
      if (!positive(s.radius_m)) return "cylinder radius must be > 0";
      break;
    case ShapeKind::kPolygon:
      for (const auto& p : s.polygon) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return "polygon points must be finite";
      }
      if (!is_convex_ccw(s.polygon)) return "polygon must be convex, vertices counter-clockwise";
      break;
  }
  return std::nullopt;
}

Obstacle door_leaf(const Gateway& g, double thickness_m, double height_m) {
  Obstacle o;
  o.id = g.id;
  o.shape.kind = ShapeKind::kBox;
  o.shape.size_x_m = g.width_m;
  o.shape.size_y_m = thickness_m;
  o.shape.height_m = height_m;
  o.pose = {g.centre.x, g.centre.y, g.wall_direction};
  return o;
}

}  // namespace fzm::sim
