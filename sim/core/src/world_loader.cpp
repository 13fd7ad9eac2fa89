// World files (docs/sim.md): bodies, sectors, gateways, places, robots and
// arms. Everything is checked before anything is returned.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <set>

#include "fzm/config/params.hpp"
#include "fzm/sim/loader.hpp"
#include "fzm/sim/robots.hpp"
#include "loader_map.hpp"

namespace fzm::sim {

namespace detail {
namespace {

Shape read_shape(Map& m) {
  Shape s;
  const auto kind = m.req<std::string>("shape");
  if (kind == "box") {
    s.kind = ShapeKind::kBox;
    const auto size = m.req<Vec2>("size");
    if (!(size.x > 0 && size.y > 0)) m.fail(m.node()["size"], m.field("size"), "sides must be > 0");
    s.size_x_m = size.x;
    s.size_y_m = size.y;
  } else if (kind == "cylinder") {
    s.kind = ShapeKind::kCylinder;
    s.radius_m = m.length("radius_m");
  } else if (kind == "polygon") {
    s.kind = ShapeKind::kPolygon;
    s.polygon = m.req<std::vector<Vec2>>("points");
    if (s.polygon.size() < 3)
      m.fail(m.node()["points"], m.field("points"), "a polygon needs at least 3 points");
    if (!is_convex_ccw(s.polygon)) {
      m.fail(m.node()["points"], m.field("points"), "the polygon must be convex, vertices counter-clockwise");
    }
  } else {
    m.fail(m.node()["shape"], m.field("shape"), "unknown shape '" + kind + "' (box, cylinder or polygon)");
  }
  s.height_m = m.length("height_m", 1.0);
  return s;
}

Obstacle read_obstacle(Map& m) {
  Obstacle o;
  o.id = m.req<std::string>("id");
  o.shape = read_shape(m);
  o.pose = m.req<Pose2>("pose");
  return o;
}

RobotSpec read_robot(Map& m) {
  RobotSpec r;
  r.id = m.req<std::string>("id");
  r.start = m.req<Pose2>("start");
  r.radius_m = m.positive_up_to("radius_m", r.radius_m, kMaxRobotRadius_m, "m");
  r.height_m = m.length("height_m", r.height_m);
  r.max_speed_mps = m.positive_up_to("max_speed_mps", r.max_speed_mps, kMaxSpeed_mps, "m/s");
  r.min_speed_mps = m.opt<double>("min_speed_mps", r.min_speed_mps);
  if (r.min_speed_mps > 0.0) m.fail(m.node()["min_speed_mps"], m.field("min_speed_mps"), "must be <= 0");
  m.up_to("min_speed_mps", -r.min_speed_mps, kMaxSpeed_mps, "m/s backwards");
  r.start_speed_mps = m.opt<double>("start_speed_mps", 0.0);
  if (r.start_speed_mps < r.min_speed_mps || r.start_speed_mps > r.max_speed_mps) {
    m.fail(m.node()["start_speed_mps"], m.field("start_speed_mps"), "outside [min_speed_mps, max_speed_mps]");
  }
  r.max_accel_mps2 = m.positive_up_to("max_accel_mps2", r.max_accel_mps2, kMaxAccel_mps2, "m/s2");
  if (m.has("kinematics")) {
    const auto text = m.req<std::string>("kinematics");
    const auto kind = parse_kinematics(text);
    if (!kind) {
      m.fail(m.node()["kinematics"], m.field("kinematics"),
             "unknown kinematics '" + text + "' (omni or unicycle)");
    }
    r.kinematics = *kind;
  }
  if (r.kinematics == Kinematics::kUnicycle) {
    r.max_turn_rate_radps = geometry::deg2rad(m.positive_up_to(
        "max_turn_rate_dps", geometry::rad2deg(r.max_turn_rate_radps), kMaxTurnRate_dps, "deg/s"));
  } else if (m.has("max_turn_rate_dps")) {
    // A key that would change nothing is refused rather than ignored.
    m.fail(m.node()["max_turn_rate_dps"], m.field("max_turn_rate_dps"),
           "an omni robot has no turn-rate limit (max_accel_mps2 bounds its velocity vector); "
           "remove it or set kinematics: unicycle");
  } else {
    r.max_turn_rate_radps = 0.0;
  }
  r.command_timeout_s = m.positive("command_timeout_s", r.command_timeout_s);
  if (r.command_timeout_s > kMaxCommandValidity_s)
    m.fail(m.node()["command_timeout_s"], m.field("command_timeout_s"), "must be <= 60 s");
  // Unset: the default, or the nominal deceleration when that is stronger.
  r.emergency_decel_mps2 = m.positive_up_to(
      "emergency_decel_mps2", std::max(r.emergency_decel_mps2, r.max_accel_mps2), kMaxAccel_mps2, "m/s2");
  if (r.emergency_decel_mps2 < r.max_accel_mps2)
    m.fail(m.node()["emergency_decel_mps2"], m.field("emergency_decel_mps2"), "must be >= max_accel_mps2");
  if (m.has("sensors")) {
    Map s(m.reader(), m.get("sensors"), m.field("sensors"));
    auto& rs = r.sensors;
    rs.count = s.opt<int>("count", rs.count);
    if (rs.count < 1 || rs.count > 4096) s.fail(s.node()["count"], s.field("count"), "must be in [1, 4096]");
    rs.fov_rad = geometry::deg2rad(s.positive("fov_deg", 360.0));
    if (rs.fov_rad > 2.0 * std::numbers::pi + 1e-9)
      s.fail(s.node()["fov_deg"], s.field("fov_deg"), "must be <= 360");
    rs.max_range_m = s.length("max_range_m", rs.max_range_m);
    rs.min_range_m = s.non_negative("min_range_m", rs.min_range_m);
    if (rs.min_range_m >= rs.max_range_m) s.fail(s.node(), s.field("min_range_m"), "must be < max_range_m");
    rs.height_m = s.length("height_m", rs.height_m);
    rs.ring_radius_m = s.opt<double>("ring_radius_m", -1.0);
    if (s.has("ring_radius_m")) s.up_to("ring_radius_m", std::abs(rs.ring_radius_m), kMaxRobotRadius_m, "m");
    rs.noise_std_m = s.non_negative_up_to("noise_std_m", 0.0, kMaxLength_m, "m");
    rs.noise_seed = s.opt<std::uint64_t>("noise_seed", 1);
    s.finish();
  }
  if (r.sensors.ring_radius_m < 0.0) r.sensors.ring_radius_m = r.radius_m;
  return r;
}

ArmSpec read_arm(Map& m) {
  ArmSpec a;
  a.id = m.req<std::string>("id");
  a.base = m.opt<Pose2>("base", Pose2{});
  a.links_m = m.req<std::vector<double>>("links_m");
  const std::size_t n = a.links_m.size();
  if (n < 1 || n > 8) m.fail(m.node()["links_m"], m.field("links_m"), "an arm has 1 to 8 links");
  for (double l : a.links_m) {
    if (!(l > 0)) m.fail(m.node()["links_m"], m.field("links_m"), "link lengths must be > 0");
    m.up_to("links_m", l, kMaxLength_m, "m");
  }
  a.link_radius_m = m.length("link_radius_m", a.link_radius_m);
  a.link_z_m = m.length("link_z_m", a.link_z_m);
  a.motor_time_constant_s =
      m.non_negative_up_to("motor_time_constant_s", a.motor_time_constant_s, kMaxDuration_s, "s");
  a.command_timeout_s = m.positive("command_timeout_s", a.command_timeout_s);
  if (a.command_timeout_s > kMaxCommandValidity_s)
    m.fail(m.node()["command_timeout_s"], m.field("command_timeout_s"), "must be <= 60 s");
  a.emergency_decel_radps2 =
      geometry::deg2rad(m.positive("emergency_decel_dps2", geometry::rad2deg(a.emergency_decel_radps2)));
  a.scan_horizon_m = m.length("scan_horizon_m", a.scan_horizon_m);
  auto per_joint = [&](const std::string& key, double fallback) {
    std::vector<double> v = m.has(key) ? m.req<std::vector<double>>(key) : std::vector<double>(n, fallback);
    if (v.size() != n)
      m.fail(m.node()[key], m.field(key), "needs one value per link (" + std::to_string(n) + ")");
    return v;
  };
  for (double d : per_joint("max_joint_speed_dps", 90.0)) {
    if (!(d > 0)) m.fail(m.node()["max_joint_speed_dps"], m.field("max_joint_speed_dps"), "must be > 0");
    m.up_to("max_joint_speed_dps", d, kMaxTurnRate_dps, "deg/s");
    a.max_joint_speed_radps.push_back(geometry::deg2rad(d));
  }
  if (m.has("joint_limits_deg")) {
    const YAML::Node lim = m.get("joint_limits_deg");
    if (!lim.IsSequence() || lim.size() != n) {
      m.fail(lim, m.field("joint_limits_deg"), "needs one [min, max] per link (" + std::to_string(n) + ")");
    }
    for (std::size_t j = 0; j < n; ++j) {
      const auto f = m.field("joint_limits_deg") + "[" + std::to_string(j) + "]";
      const auto mm_list = m.as<std::vector<double>>(lim[j], f);
      if (mm_list.size() != 2) m.fail(lim[j], f, "expected [min, max] in degrees");
      const Vec2 mm{mm_list[0], mm_list[1]};
      if (!(mm.x < mm.y)) m.fail(lim[j], f, "min must be < max");
      if (!(std::abs(mm.x) <= kMaxAngle_deg && std::abs(mm.y) <= kMaxAngle_deg))
        m.fail(lim[j], f, "outside +-" + Map::limit_text(kMaxAngle_deg, "deg"));
      a.joint_min_rad.push_back(geometry::deg2rad(mm.x));
      a.joint_max_rad.push_back(geometry::deg2rad(mm.y));
    }
  } else {
    a.joint_min_rad.assign(n, -std::numbers::pi);
    a.joint_max_rad.assign(n, std::numbers::pi);
  }
  for (double d : per_joint("start_deg", 0.0)) a.start_rad.push_back(geometry::deg2rad(d));
  for (std::size_t j = 0; j < n; ++j) {
    if (a.start_rad[j] < a.joint_min_rad[j] || a.start_rad[j] > a.joint_max_rad[j]) {
      m.fail(m.node()["start_deg"], m.field("start_deg"),
             "joint " + std::to_string(j + 1) + " outside its limits");
    }
  }
  return a;
}

}  // namespace

Obstacle read_world_obstacle(Map& m) {
  return read_obstacle(m);
}

World parse_world(const YAML::Node& root, const std::string& file, const std::string& path) {
  World w;
  w.source = file;
  const config::Reader reader(file);
  Map m(reader, root, path);
  w.name = m.opt<std::string>("name", std::filesystem::path(file).stem().string());
  w.resolution_m = m.positive("resolution_m", w.resolution_m);
  if (w.resolution_m < 0.005 || w.resolution_m > 1.0) {
    m.fail(m.node()["resolution_m"], m.field("resolution_m"), "must be in [0.005, 1]");
  }
  const double wall_thickness = w.wall_thickness_m = m.length("wall_thickness_m", 0.1);
  const double wall_height = w.wall_height_m = m.length("wall_height_m", 1.0);

  std::set<std::string> sector_ids, body_ids, gateway_ids, place_ids, robot_ids, arm_ids;
  std::map<std::string, int> sector_lines;
  // The items the whole-world checks below point at.
  std::vector<std::pair<YAML::Node, std::string>> wall_items, obstacle_items, robot_items, place_items;
  for_each_item(m, "sectors", [&](Map& s) {
    Sector sec;
    sec.id = s.req<std::string>("id");
    unique_id(s, sector_ids, sec.id, "sector");
    const auto kind = s.req<std::string>("kind");
    if (kind == "room")
      sec.kind = SectorKind::kRoom;
    else if (kind == "corridor")
      sec.kind = SectorKind::kCorridor;
    else if (kind == "junction")
      sec.kind = SectorKind::kJunction;
    else
      s.fail(s.node()["kind"], s.field("kind"), "unknown kind '" + kind + "' (room, corridor or junction)");
    sec.frame = s.opt<Pose2>("frame", Pose2{});
    sec.outline = s.req<std::vector<Vec2>>("outline");
    if (sec.outline.size() < 3) s.fail(s.node()["outline"], s.field("outline"), "needs at least 3 points");
    w.sectors.push_back(std::move(sec));
  });
  for_each_item(m, "walls", [&](Map& s) {
    Wall wall;
    wall.id = s.req<std::string>("id");
    unique_id(s, body_ids, "wall/" + wall.id, "wall");
    wall.from = s.req<Vec2>("from");
    wall.to = s.req<Vec2>("to");
    if (norm(wall.to - wall.from) < 1e-6)
      s.fail(s.node()["to"], s.field("to"), "a wall needs two distinct ends");
    wall.thickness_m = s.length("thickness_m", wall_thickness);
    if (wall.thickness_m < w.resolution_m) {
      s.fail(s.node(), s.field("thickness_m"),
             "thinner than the OctoMap resolution: the sensors would miss it");
    }
    wall.height_m = s.length("height_m", wall_height);
    w.walls.push_back(wall);
    wall_items.emplace_back(s.node(), s.path());
  });
  for_each_item(m, "gateways", [&](Map& s) {
    Gateway g;
    g.id = s.req<std::string>("id");
    unique_id(s, gateway_ids, g.id, "gateway");
    const auto kind = s.req<std::string>("kind");
    if (kind == "door")
      g.kind = GatewayKind::kDoor;
    else if (kind == "opening")
      g.kind = GatewayKind::kOpening;
    else
      s.fail(s.node()["kind"], s.field("kind"), "unknown kind '" + kind + "' (door or opening)");
    g.sectors = s.opt<std::vector<std::string>>("sectors", {});
    if (!g.sectors.empty() && g.sectors.size() != 2) {
      s.fail(s.node()["sectors"], s.field("sectors"), "a gateway joins exactly two sectors");
    }
    for (const auto& sec : g.sectors) {
      if (!sector_ids.count(sec))
        s.fail(s.node()["sectors"], s.field("sectors"), "unknown sector '" + sec + "'");
    }
    g.centre = s.req<Vec2>("centre");
    g.width_m = s.length("width_m");
    const auto wall = s.req<std::string>("wall");
    if (wall == "horizontal")
      g.wall_direction = 0.0;
    else if (wall == "vertical")
      g.wall_direction = std::numbers::pi / 2;
    else
      s.fail(s.node()["wall"], s.field("wall"), "expected horizontal or vertical");
    g.open = s.opt<bool>("open", true);
    if (g.kind == GatewayKind::kOpening && !g.open)
      s.fail(s.node()["open"], s.field("open"), "an opening cannot be closed");
    w.gateways.push_back(std::move(g));
  });
  for_each_item(m, "obstacles", [&](Map& s) {
    auto o = read_obstacle(s);
    unique_id(s, body_ids, "obstacle/" + o.id, "obstacle");
    w.obstacles.push_back(std::move(o));
    obstacle_items.emplace_back(s.node(), s.path());
  });
  for_each_item(m, "objects", [&](Map& s) {
    // A named object: a body (an obstacle like any other) and a place.
    auto o = read_obstacle(s);
    unique_id(s, body_ids, "obstacle/" + o.id, "object");
    Place p;
    p.id = o.id;
    p.sector = s.req<std::string>("sector");
    if (!sector_ids.count(p.sector))
      s.fail(s.node()["sector"], s.field("sector"), "unknown sector '" + p.sector + "'");
    p.pose = s.req<Pose2>("place");
    if (!place_ids.insert(p.id).second)
      s.fail(s.node()["id"], s.field("id"), "duplicate place id '" + p.id + "'");
    w.places.push_back(p);
    place_items.emplace_back(s.node()["place"], s.field("place"));
    w.obstacles.push_back(std::move(o));
    obstacle_items.emplace_back(s.node(), s.path());
  });
  for_each_item(m, "places", [&](Map& s) {
    Place p;
    p.id = s.req<std::string>("id");
    if (!place_ids.insert(p.id).second)
      s.fail(s.node()["id"], s.field("id"), "duplicate place id '" + p.id + "'");
    p.sector = s.req<std::string>("sector");
    if (!sector_ids.count(p.sector))
      s.fail(s.node()["sector"], s.field("sector"), "unknown sector '" + p.sector + "'");
    p.pose = s.req<Pose2>("pose");
    w.places.push_back(p);
    place_items.emplace_back(s.node()["pose"], s.field("pose"));
  });
  for_each_item(m, "moving_obstacles", [&](Map& s) {
    MovingObstacle o;
    o.id = s.req<std::string>("id");
    unique_id(s, body_ids, "obstacle/" + o.id, "moving obstacle");
    o.shape = read_shape(s);
    o.theta = geometry::deg2rad(s.opt<double>("theta_deg", 0.0));
    s.up_to("theta_deg", std::abs(geometry::rad2deg(o.theta)), kMaxAngle_deg, "deg");
    o.path = s.req<std::vector<Vec2>>("path");
    if (o.path.empty()) s.fail(s.node()["path"], s.field("path"), "needs at least one waypoint");
    o.speed_mps = s.non_negative_up_to("speed_mps", 0.0, kMaxSpeed_mps, "m/s");
    o.loop = s.opt<bool>("loop", false);
    o.start_delay_s = s.non_negative_up_to("start_delay_s", 0.0, kMaxDuration_s, "s");
    if (s.has("dwell_s")) {
      o.dwell_s = s.req<std::vector<double>>("dwell_s");
      if (o.dwell_s.size() != o.path.size()) {
        s.fail(s.node()["dwell_s"], s.field("dwell_s"),
               "needs one standing time per waypoint (" + std::to_string(o.path.size()) + "), has " +
                   std::to_string(o.dwell_s.size()));
      }
      for (double d : o.dwell_s) {
        if (!(d >= 0.0 && d <= kMaxDuration_s)) {
          s.fail(s.node()["dwell_s"], s.field("dwell_s"),
                 "standing times must be in [0, " + std::to_string(kMaxDuration_s) + "] s");
        }
      }
    }
    if (s.has("behavior")) {
      const auto text = s.req<std::string>("behavior");
      const auto behavior = parse_mover_behavior(text);
      if (!behavior) {
        s.fail(s.node()["behavior"], s.field("behavior"),
               "unknown behavior '" + text + "' (scripted, pedestrian or distracted)");
      }
      o.behavior = *behavior;
      if (o.behavior != MoverBehavior::kScripted && o.shape.kind != ShapeKind::kCylinder) {
        s.fail(s.node()["shape"], s.field("shape"), "a pedestrian is a cylinder");
      }
    }
    w.moving_obstacles.push_back(std::move(o));
  });
  for_each_item(m, "robots", [&](Map& s) {
    auto r = read_robot(s);
    unique_id(s, robot_ids, r.id, "robot");
    w.robots.push_back(std::move(r));
    robot_items.emplace_back(s.node()["start"], s.field("start"));
  });
  for_each_item(m, "arms", [&](Map& s) {
    auto a = read_arm(s);
    unique_id(s, arm_ids, a.id, "arm");
    w.arms.push_back(std::move(a));
  });
  m.finish();

  // The OctoMap's cost, bounded where the file says what makes it large.
  const double top = octree_top(w);
  std::uint64_t cost = 0;
  auto add_cost = [&](const Shape& shape, const Pose2& pose, const std::pair<YAML::Node, std::string>& at) {
    if (!within_octree_reach(shape, pose, w.resolution_m)) {
      m.fail(at.first, at.second,
             "reaches beyond the OctoMap: |x|, |y| < " +
                 config::format_number(octree_reach_m(w.resolution_m)) + " m at resolution_m " +
                 config::format_number(w.resolution_m) + " (the limits of docs/sim.md)");
    }
    const std::uint64_t c = octree_cost(shape, pose, w.resolution_m, top);
    cost = c > kMaxOctreeCost - std::min(cost, kMaxOctreeCost) ? kMaxOctreeCost + 1 : cost + c;
    if (cost > kMaxOctreeCost) {
      m.fail(at.first, at.second,
             "the OctoMap of the static bodies would exceed " + std::to_string(kMaxOctreeCost) +
                 " voxel visits with this body (at resolution_m " + config::format_number(w.resolution_m) +
                 "; the limits of docs/sim.md): make it smaller or the resolution coarser");
    }
  };
  for (std::size_t i = 0; i < w.walls.size(); ++i)
    add_cost(wall_shape(w.walls[i]), wall_pose(w.walls[i]), wall_items[i]);
  for (std::size_t i = 0; i < w.obstacles.size(); ++i)
    add_cost(w.obstacles[i].shape, w.obstacles[i].pose, obstacle_items[i]);

  // Robots start, and places lie, inside the walls and outside every body.
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    if (auto why = place_problem(w, w.robots[i].start.position()))
      m.fail(robot_items[i].first, robot_items[i].second, "the robot would start " + *why);
  }
  for (std::size_t i = 0; i < w.places.size(); ++i) {
    if (auto why = place_problem(w, w.places[i].pose.position()))
      m.fail(place_items[i].first, place_items[i].second, "the place is " + *why);
  }
  return w;
}

Shape wall_shape(const Wall& wall) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size_x_m = norm(wall.to - wall.from);
  s.size_y_m = wall.thickness_m;
  s.height_m = wall.height_m;
  return s;
}

Pose2 wall_pose(const Wall& wall) {
  const Vec2 mid = (wall.from + wall.to) * 0.5;
  return {mid.x, mid.y, std::atan2(wall.to.y - wall.from.y, wall.to.x - wall.from.x)};
}

std::optional<std::string> place_problem(const World& w, Vec2 p) {
  if (!w.walls.empty()) {
    double lo_x = w.walls.front().from.x, hi_x = lo_x, lo_y = w.walls.front().from.y, hi_y = lo_y;
    for (const auto& wall : w.walls) {
      for (const Vec2 e : {wall.from, wall.to}) {
        lo_x = std::min(lo_x, e.x - 0.5 * wall.thickness_m),
        hi_x = std::max(hi_x, e.x + 0.5 * wall.thickness_m);
        lo_y = std::min(lo_y, e.y - 0.5 * wall.thickness_m),
        hi_y = std::max(hi_y, e.y + 0.5 * wall.thickness_m);
      }
    }
    // Only walls that span an area bound the world (a test's lone wall does not).
    const bool spans_area = hi_x - lo_x >= 1.0 && hi_y - lo_y >= 1.0;
    if (spans_area && (p.x < lo_x || p.x > hi_x || p.y < lo_y || p.y > hi_y)) {
      return "outside the walls (they span x " + config::format_number(lo_x) + " to " +
             config::format_number(hi_x) + ", y " + config::format_number(lo_y) + " to " +
             config::format_number(hi_y) + ")";
    }
  }
  auto inside = [&](const Shape& shape, const Pose2& pose) {
    if (shape.kind == ShapeKind::kCylinder) return norm(p - pose.position()) < shape.radius_m;
    return geometry::point_in_polygon(p, shape.outline(pose));
  };
  for (const auto& wall : cut_gateways(w.walls, w.gateways)) {
    if (inside(wall_shape(wall), wall_pose(wall))) return "inside wall '" + wall.id + "'";
  }
  for (const auto& o : w.obstacles) {
    if (inside(o.shape, o.pose)) return "inside obstacle '" + o.id + "'";
  }
  return std::nullopt;
}

}  // namespace detail

World load_world_text(const std::string& text, const std::string& name) {
  return detail::as_load_error([&] {
    const YAML::Node root = config::parse(text, name, "YAML syntax: ");
    if (!root.IsMap()) throw LoadError(name, 0, "", "expected a mapping at the top level");
    return detail::parse_world(root, name, "");
  });
}

World load_world_file(const std::string& path) {
  return load_world_text(detail::as_load_error([&] { return config::read_text(path); }), path);
}

}  // namespace fzm::sim
