#include "fzm/sim/loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace fzm::sim {

namespace {

int line_of(const YAML::Node& node) {
  const auto mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

// One YAML mapping being read: records the keys used, so finish() can refuse
// the ones nobody asked for (a typo must not pass silently).
class Map {
 public:
  Map(const std::string& file, const YAML::Node& node, std::string path)
      : file_(file), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) fail(node_, path_, "expected a mapping");
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& message) const {
    throw LoadError(file_, line_of(at), field, message);
  }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

  bool has(const std::string& key) {
    used_.insert(key);
    return static_cast<bool>(node_[key]);
  }
  YAML::Node get(const std::string& key) {
    used_.insert(key);
    const YAML::Node n = node_[key];
    if (!n) fail(node_, field(key), "missing");
    return n;
  }

  template <class T>
  T req(const std::string& key) {
    return as<T>(get(key), field(key));
  }
  template <class T>
  T opt(const std::string& key, T fallback) {
    if (!has(key)) return fallback;
    return as<T>(node_[key], field(key));
  }
  double positive(const std::string& key, std::optional<double> fallback = {}) {
    const double v = fallback && !has(key) ? *fallback : req<double>(key);
    if (!(v > 0.0)) fail(node_[key] ? node_[key] : node_, field(key), "must be > 0");
    return v;
  }
  double non_negative(const std::string& key, double fallback) {
    const double v = opt<double>(key, fallback);
    if (!(v >= 0.0)) fail(node_[key], field(key), "must be >= 0");
    return v;
  }

  void finish() const {
    for (const auto& kv : node_) {
      const auto key = kv.first.as<std::string>();
      if (!used_.count(key)) fail(kv.first, field(key), "unknown key");
    }
  }

  template <class T>
  T as(const YAML::Node& n, const std::string& f) const;

 private:
  const std::string& file_;
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

template <>
double Map::as<double>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsScalar()) fail(n, f, "expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v)) fail(n, f, "expected a finite number");
  return v;
}
template <>
std::int64_t Map::as<std::int64_t>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsScalar()) fail(n, f, "expected an integer");
  long long v = 0;
  if (!YAML::convert<long long>::decode(n, v)) fail(n, f, "expected an integer");
  return v;
}
template <>
int Map::as<int>(const YAML::Node& n, const std::string& f) const {
  const auto v = as<std::int64_t>(n, f);
  if (v < -1000000000 || v > 1000000000) fail(n, f, "integer out of range");
  return static_cast<int>(v);
}
template <>
std::uint64_t Map::as<std::uint64_t>(const YAML::Node& n, const std::string& f) const {
  const auto v = as<std::int64_t>(n, f);
  if (v < 0) fail(n, f, "must be >= 0");
  return static_cast<std::uint64_t>(v);
}
template <>
bool Map::as<bool>(const YAML::Node& n, const std::string& f) const {
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(n, f, "expected true or false");
  return v;
}
template <>
std::string Map::as<std::string>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsScalar()) fail(n, f, "expected a string");
  return n.Scalar();
}
template <>
std::vector<double> Map::as<std::vector<double>>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence()) fail(n, f, "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(as<double>(n[i], f + "[" + std::to_string(i) + "]"));
  return out;
}
template <>
std::vector<std::string> Map::as<std::vector<std::string>>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence()) fail(n, f, "expected a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(as<std::string>(n[i], f + "[" + std::to_string(i) + "]"));
  }
  return out;
}
template <>
Vec2 Map::as<Vec2>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence() || n.size() != 2) fail(n, f, "expected a point [x, y] in metres");
  return {as<double>(n[0], f + "[0]"), as<double>(n[1], f + "[1]")};
}
template <>
std::vector<Vec2> Map::as<std::vector<Vec2>>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence()) fail(n, f, "expected a list of points [x, y]");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(as<Vec2>(n[i], f + "[" + std::to_string(i) + "]"));
  return out;
}
// A pose: {x, y, theta_deg} (theta_deg optional, default 0).
template <>
Pose2 Map::as<Pose2>(const YAML::Node& n, const std::string& f) const {
  Map m(file_, n, f);
  Pose2 p{m.req<double>("x"), m.req<double>("y"), geometry::deg2rad(m.opt<double>("theta_deg", 0.0))};
  m.finish();
  return p;
}

// Iterates a list of mappings under `key` (absent: nothing).
template <class F>
void for_each_item(Map& parent, const std::string& key, F&& f) {
  if (!parent.has(key)) return;
  const YAML::Node list = parent.get(key);
  if (!list.IsSequence()) parent.fail(list, parent.field(key), "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    Map item(parent.file(), list[i], parent.field(key) + "[" + std::to_string(i) + "]");
    f(item);
    item.finish();
  }
}

void unique_id(Map& m, std::set<std::string>& seen, const std::string& id, const std::string& what) {
  if (id.empty()) m.fail(m.node()["id"], m.field("id"), "empty " + what + " id");
  if (!seen.insert(id).second)
    m.fail(m.node()["id"], m.field("id"), "duplicate " + what + " id '" + id + "'");
}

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
    s.radius_m = m.positive("radius_m");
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
  s.height_m = m.positive("height_m", 1.0);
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
  r.radius_m = m.positive("radius_m", r.radius_m);
  r.height_m = m.positive("height_m", r.height_m);
  r.max_speed_mps = m.positive("max_speed_mps", r.max_speed_mps);
  r.min_speed_mps = m.opt<double>("min_speed_mps", r.min_speed_mps);
  if (r.min_speed_mps > 0.0) m.fail(m.node()["min_speed_mps"], m.field("min_speed_mps"), "must be <= 0");
  r.start_speed_mps = m.opt<double>("start_speed_mps", 0.0);
  if (r.start_speed_mps < r.min_speed_mps || r.start_speed_mps > r.max_speed_mps) {
    m.fail(m.node()["start_speed_mps"], m.field("start_speed_mps"), "outside [min_speed_mps, max_speed_mps]");
  }
  r.max_accel_mps2 = m.positive("max_accel_mps2", r.max_accel_mps2);
  r.max_turn_rate_radps =
      geometry::deg2rad(m.positive("max_turn_rate_dps", geometry::rad2deg(r.max_turn_rate_radps)));
  if (m.has("sensors")) {
    Map s(m.file(), m.get("sensors"), m.field("sensors"));
    auto& rs = r.sensors;
    rs.count = s.opt<int>("count", rs.count);
    if (rs.count < 1 || rs.count > 4096) s.fail(s.node()["count"], s.field("count"), "must be in [1, 4096]");
    rs.fov_rad = geometry::deg2rad(s.positive("fov_deg", 360.0));
    if (rs.fov_rad > 2.0 * std::numbers::pi + 1e-9)
      s.fail(s.node()["fov_deg"], s.field("fov_deg"), "must be <= 360");
    rs.max_range_m = s.positive("max_range_m", rs.max_range_m);
    rs.min_range_m = s.non_negative("min_range_m", rs.min_range_m);
    if (rs.min_range_m >= rs.max_range_m) s.fail(s.node(), s.field("min_range_m"), "must be < max_range_m");
    rs.height_m = s.positive("height_m", rs.height_m);
    rs.ring_radius_m = s.opt<double>("ring_radius_m", -1.0);
    rs.noise_std_m = s.non_negative("noise_std_m", 0.0);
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
  }
  a.link_radius_m = m.positive("link_radius_m", a.link_radius_m);
  a.link_z_m = m.positive("link_z_m", a.link_z_m);
  a.motor_time_constant_s = m.non_negative("motor_time_constant_s", a.motor_time_constant_s);
  a.scan_horizon_m = m.positive("scan_horizon_m", a.scan_horizon_m);
  auto per_joint = [&](const std::string& key, double fallback) {
    std::vector<double> v = m.has(key) ? m.req<std::vector<double>>(key) : std::vector<double>(n, fallback);
    if (v.size() != n)
      m.fail(m.node()[key], m.field(key), "needs one value per link (" + std::to_string(n) + ")");
    return v;
  };
  for (double d : per_joint("max_joint_speed_dps", 90.0)) {
    if (!(d > 0)) m.fail(m.node()["max_joint_speed_dps"], m.field("max_joint_speed_dps"), "must be > 0");
    a.max_joint_speed_radps.push_back(geometry::deg2rad(d));
  }
  if (m.has("joint_limits_deg")) {
    const YAML::Node lim = m.get("joint_limits_deg");
    if (!lim.IsSequence() || lim.size() != n) {
      m.fail(lim, m.field("joint_limits_deg"), "needs one [min, max] per link (" + std::to_string(n) + ")");
    }
    for (std::size_t j = 0; j < n; ++j) {
      const auto f = m.field("joint_limits_deg") + "[" + std::to_string(j) + "]";
      const Vec2 mm = m.as<Vec2>(lim[j], f);
      if (!(mm.x < mm.y)) m.fail(lim[j], f, "min must be < max");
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

World parse_world(const YAML::Node& root, const std::string& file, const std::string& path) {
  World w;
  w.source = file;
  Map m(file, root, path);
  w.name = m.opt<std::string>("name", std::filesystem::path(file).stem().string());
  w.resolution_m = m.positive("resolution_m", w.resolution_m);
  if (w.resolution_m < 0.005 || w.resolution_m > 1.0) {
    m.fail(m.node()["resolution_m"], m.field("resolution_m"), "must be in [0.005, 1]");
  }
  const double wall_thickness = w.wall_thickness_m = m.positive("wall_thickness_m", 0.1);
  const double wall_height = w.wall_height_m = m.positive("wall_height_m", 1.0);

  std::set<std::string> sector_ids, body_ids, gateway_ids, place_ids, robot_ids, arm_ids;
  std::map<std::string, int> sector_lines;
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
    wall.thickness_m = s.positive("thickness_m", wall_thickness);
    if (wall.thickness_m < w.resolution_m) {
      s.fail(s.node(), s.field("thickness_m"),
             "thinner than the OctoMap resolution: the sensors would miss it");
    }
    wall.height_m = s.positive("height_m", wall_height);
    w.walls.push_back(wall);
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
    g.width_m = s.positive("width_m");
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
    w.obstacles.push_back(std::move(o));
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
  });
  for_each_item(m, "moving_obstacles", [&](Map& s) {
    MovingObstacle o;
    o.id = s.req<std::string>("id");
    unique_id(s, body_ids, "obstacle/" + o.id, "moving obstacle");
    o.shape = read_shape(s);
    o.theta = geometry::deg2rad(s.opt<double>("theta_deg", 0.0));
    o.path = s.req<std::vector<Vec2>>("path");
    if (o.path.empty()) s.fail(s.node()["path"], s.field("path"), "needs at least one waypoint");
    o.speed_mps = s.non_negative("speed_mps", 0.0);
    o.loop = s.opt<bool>("loop", false);
    o.start_delay_s = s.non_negative("start_delay_s", 0.0);
    w.moving_obstacles.push_back(std::move(o));
  });
  for_each_item(m, "robots", [&](Map& s) {
    auto r = read_robot(s);
    unique_id(s, robot_ids, r.id, "robot");
    w.robots.push_back(std::move(r));
  });
  for_each_item(m, "arms", [&](Map& s) {
    auto a = read_arm(s);
    unique_id(s, arm_ids, a.id, "arm");
    w.arms.push_back(std::move(a));
  });
  m.finish();
  return w;
}

YAML::Node parse_yaml(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw LoadError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "YAML syntax: " + e.msg);
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LoadError(path, 0, "", "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw LoadError(path, 0, "", "cannot read file");
  return ss.str();
}

Obstacle read_world_obstacle(Map& m) {
  return read_obstacle(m);
}

WorldChange read_change(Map& m, const World& w) {
  int kinds = 0;
  WorldChange change;
  auto gateway = [&](const std::string& key) {
    const auto id = m.req<std::string>(key);
    if (!w.find_gateway(id)) m.fail(m.node()[key], m.field(key), "unknown gateway '" + id + "'");
    return id;
  };
  if (m.has("open_gateway")) change = OpenGateway{gateway("open_gateway")}, ++kinds;
  if (m.has("close_gateway")) {
    const auto id = gateway("close_gateway");
    if (w.find_gateway(id)->kind == GatewayKind::kOpening) {
      m.fail(m.node()["close_gateway"], m.field("close_gateway"),
             "'" + id + "' is an opening: it cannot close");
    }
    change = CloseGateway{id}, ++kinds;
  }
  if (m.has("add_obstacle")) {
    Map o(m.file(), m.get("add_obstacle"), m.field("add_obstacle"));
    change = AddObstacle{read_world_obstacle(o)};
    o.finish();
    ++kinds;
  }
  if (m.has("move_obstacle")) {
    Map o(m.file(), m.get("move_obstacle"), m.field("move_obstacle"));
    change = MoveObstacle{o.req<std::string>("id"), o.req<Pose2>("pose")};
    o.finish();
    ++kinds;
  }
  if (m.has("remove_obstacle")) change = RemoveObstacle{m.req<std::string>("remove_obstacle")}, ++kinds;
  if (kinds != 1) {
    m.fail(m.node(), m.path(),
           "an event has exactly one of open_gateway, close_gateway, add_obstacle, move_obstacle, "
           "remove_obstacle");
  }
  return change;
}

Scenario parse_scenario(const YAML::Node& root, const std::string& file, const std::string& base_dir) {
  Scenario sc;
  sc.source = file;
  Map m(file, root, "");
  sc.name = m.opt<std::string>("name", std::filesystem::path(file).stem().string());
  sc.description = m.opt<std::string>("description", "");
  {
    const YAML::Node wn = m.get("world");
    if (wn.IsScalar()) {
      auto p = std::filesystem::path(wn.Scalar());
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      sc.world = load_world_file(p.lexically_normal().string());
    } else {
      sc.world = parse_world(wn, file, "world");
    }
  }
  if (m.has("clock")) {
    Map c(file, m.get("clock"), "clock");
    sc.clock.dt_s = c.positive("dt_s", sc.clock.dt_s);
    if (sc.clock.dt_s > 1.0) c.fail(c.node()["dt_s"], c.field("dt_s"), "must be <= 1 s");
    const auto mode = c.opt<std::string>("mode", "lockstep");
    if (mode == "lockstep")
      sc.clock.mode = ClockMode::kLockstep;
    else if (mode == "realtime")
      sc.clock.mode = ClockMode::kRealtime;
    else
      c.fail(c.node()["mode"], c.field("mode"), "expected lockstep or realtime");
    sc.clock.step_timeout_s = c.positive("step_timeout_s", sc.clock.step_timeout_s);
    sc.clock.max_consecutive_timeouts =
        c.opt<int>("max_consecutive_timeouts", sc.clock.max_consecutive_timeouts);
    if (sc.clock.max_consecutive_timeouts < 1) {
      c.fail(c.node()["max_consecutive_timeouts"], c.field("max_consecutive_timeouts"), "must be >= 1");
    }
    sc.clock.startup_timeout_s = c.positive("startup_timeout_s", sc.clock.startup_timeout_s);
    sc.clock.realtime_factor = c.positive("realtime_factor", sc.clock.realtime_factor);
    c.finish();
  }
  if (m.has("end")) {
    Map e(file, m.get("end"), "end");
    sc.end.step_limit = e.opt<std::uint64_t>("step_limit", sc.end.step_limit);
    if (sc.end.step_limit < 1) e.fail(e.node()["step_limit"], e.field("step_limit"), "must be >= 1");
    sc.end.time_limit_s = e.non_negative("time_limit_s", 0.0);
    sc.end.end_on_collision = e.opt<bool>("end_on_collision", false);
    e.finish();
  }
  for_each_item(m, "starts", [&](Map& st) {
    // Start states that differ from the world file's.
    if (st.has("robot")) {
      const auto id = st.req<std::string>("robot");
      auto it = std::find_if(sc.world.robots.begin(), sc.world.robots.end(),
                             [&](const RobotSpec& r) { return r.id == id; });
      if (it == sc.world.robots.end())
        st.fail(st.node()["robot"], st.field("robot"), "unknown robot '" + id + "'");
      it->start = st.req<Pose2>("pose");
    } else if (st.has("arm")) {
      const auto id = st.req<std::string>("arm");
      auto it = std::find_if(sc.world.arms.begin(), sc.world.arms.end(),
                             [&](const ArmSpec& a) { return a.id == id; });
      if (it == sc.world.arms.end()) st.fail(st.node()["arm"], st.field("arm"), "unknown arm '" + id + "'");
      const auto deg = st.req<std::vector<double>>("joints_deg");
      if (deg.size() != it->links_m.size())
        st.fail(st.node()["joints_deg"], st.field("joints_deg"), "needs one angle per joint");
      for (std::size_t j = 0; j < deg.size(); ++j) {
        it->start_rad[j] = geometry::deg2rad(deg[j]);
        if (it->start_rad[j] < it->joint_min_rad[j] || it->start_rad[j] > it->joint_max_rad[j]) {
          st.fail(st.node()["joints_deg"], st.field("joints_deg"),
                  "joint " + std::to_string(j + 1) + " outside its limits");
        }
      }
    } else {
      st.fail(st.node(), st.path(), "a start names a robot (with pose) or an arm (with joints_deg)");
    }
  });
  for_each_item(m, "processes", [&](Map& p) {
    ProcessRef ref;
    ref.name = p.req<std::string>("name");
    if (ref.name.empty()) p.fail(p.node()["name"], p.field("name"), "empty process name");
    ref.args = p.opt<std::vector<std::string>>("args", {});
    sc.processes.push_back(std::move(ref));
  });
  if (m.has("lockstep")) {
    Map l(file, m.get("lockstep"), "lockstep");
    sc.wait_robots = l.opt<std::vector<std::string>>("robots", {});
    sc.wait_arms = l.opt<std::vector<std::string>>("arms", {});
    for (const auto& id : sc.wait_robots) {
      if (!sc.world.find_robot(id))
        l.fail(l.node()["robots"], l.field("robots"), "unknown robot '" + id + "'");
    }
    for (const auto& id : sc.wait_arms) {
      if (!sc.world.find_arm(id)) l.fail(l.node()["arms"], l.field("arms"), "unknown arm '" + id + "'");
    }
    l.finish();
  }
  for_each_item(m, "goals", [&](Map& g) {
    if (g.has("robot") && g.has("place")) {
      MissionGoal goal;
      goal.robot_id = g.req<std::string>("robot");
      if (!sc.world.find_robot(goal.robot_id))
        g.fail(g.node()["robot"], g.field("robot"), "unknown robot '" + goal.robot_id + "'");
      goal.place = g.req<std::string>("place");
      goal.tolerance_m = g.positive("tolerance_m", goal.tolerance_m);
      sc.goals.emplace_back(goal);
    } else if (g.has("robot")) {
      RobotGoal goal;
      goal.robot_id = g.req<std::string>("robot");
      if (!sc.world.find_robot(goal.robot_id))
        g.fail(g.node()["robot"], g.field("robot"), "unknown robot '" + goal.robot_id + "'");
      goal.position = g.req<Vec2>("position");
      goal.tolerance_m = g.positive("tolerance_m", goal.tolerance_m);
      goal.max_speed_mps = g.positive("max_speed_mps", goal.max_speed_mps);
      goal.stop_at_goal = g.opt<bool>("stop_at_goal", true);
      sc.goals.emplace_back(goal);
    } else if (g.has("arm")) {
      ArmGoal goal;
      goal.arm_id = g.req<std::string>("arm");
      const ArmSpec* arm = sc.world.find_arm(goal.arm_id);
      if (!arm) g.fail(g.node()["arm"], g.field("arm"), "unknown arm '" + goal.arm_id + "'");
      const auto deg = g.req<std::vector<double>>("joints_deg");
      if (deg.size() != arm->links_m.size()) {
        g.fail(g.node()["joints_deg"], g.field("joints_deg"),
               "needs one angle per joint (" + std::to_string(arm->links_m.size()) + ")");
      }
      for (std::size_t j = 0; j < deg.size(); ++j) {
        const double r = geometry::deg2rad(deg[j]);
        if (r < arm->joint_min_rad[j] || r > arm->joint_max_rad[j]) {
          g.fail(g.node()["joints_deg"], g.field("joints_deg"),
                 "joint " + std::to_string(j + 1) + " outside its limits");
        }
        goal.joints_rad.push_back(r);
      }
      goal.tolerance_rad =
          geometry::deg2rad(g.positive("tolerance_deg", geometry::rad2deg(goal.tolerance_rad)));
      sc.goals.emplace_back(goal);
    } else {
      g.fail(g.node(), g.path(), "a goal names a robot (with position or place) or an arm");
    }
  });
  for_each_item(m, "events", [&](Map& e) {
    ScriptedChange ev;
    const bool by_step = e.has("at_step"), by_time = e.has("at_s");
    if (by_step == by_time) e.fail(e.node(), e.path(), "an event has exactly one of at_step, at_s");
    ev.at_step = by_step
                     ? e.req<std::uint64_t>("at_step")
                     : static_cast<std::uint64_t>(std::llround(e.non_negative("at_s", 0.0) / sc.clock.dt_s));
    ev.change = read_change(e, sc.world);
    sc.events.push_back(std::move(ev));
  });
  std::stable_sort(sc.events.begin(), sc.events.end(),
                   [](const ScriptedChange& a, const ScriptedChange& b) { return a.at_step < b.at_step; });
  m.finish();
  return sc;
}

}  // namespace

World load_world_text(const std::string& text, const std::string& name) {
  const YAML::Node root = parse_yaml(text, name);
  if (!root.IsMap()) throw LoadError(name, 0, "", "expected a mapping at the top level");
  return parse_world(root, name, "");
}

World load_world_file(const std::string& path) {
  return load_world_text(read_text(path), path);
}

Scenario load_scenario_text(const std::string& text, const std::string& name, const std::string& base_dir) {
  const YAML::Node root = parse_yaml(text, name);
  if (!root.IsMap()) throw LoadError(name, 0, "", "expected a mapping at the top level");
  return parse_scenario(root, name, base_dir);
}

Scenario load_scenario_file(const std::string& path) {
  const auto base = std::filesystem::path(path).parent_path().string();
  return load_scenario_text(read_text(path), path, base.empty() ? "." : base);
}

}  // namespace fzm::sim
