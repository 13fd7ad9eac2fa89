#include "fzm/logger/foxglove/scene.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "fzm/config/json.hpp"
#include "fzm/contract/topics.hpp"

namespace fzm::logger::foxglove {

namespace topics = contract::topics;
using config::json_string;

namespace {

// ---- reading decoded samples

const Value* path(const Value& v, std::initializer_list<std::string_view> names) {
  const Value* at = &v;
  for (const auto n : names) {
    at = at->field(n);
    if (at == nullptr) return nullptr;
  }
  return at;
}

double num(const Value* v, double fallback = 0.0) {
  if (v == nullptr) return fallback;
  switch (v->kind) {
    case Value::Kind::kFloat:
      return v->f;
    case Value::Kind::kInt:
      return static_cast<double>(v->i);
    case Value::Kind::kUInt:
      return static_cast<double>(v->u);
    default:
      return fallback;
  }
}

std::string str(const Value* v) {
  return v != nullptr ? v->s : std::string();
}
bool flag(const Value* v) {
  return v != nullptr && v->kind == Value::Kind::kBool && v->b;
}

// ---- writing JSON: numbers finite by construction (non-finite ones become 0,
// which the schema accepts; JSON has no NaN).

std::string n(double v) {
  return config::json_number(std::isfinite(v) ? v : 0.0, 9);
}

std::string time_json(std::int64_t ns) {
  if (ns < 0) ns = 0;
  return "{\"sec\":" + std::to_string(ns / 1000000000) + ",\"nsec\":" + std::to_string(ns % 1000000000) + "}";
}

struct Color {
  double r, g, b, a;
};
std::string color_json(Color c) {
  return "{\"r\":" + n(c.r) + ",\"g\":" + n(c.g) + ",\"b\":" + n(c.b) + ",\"a\":" + n(c.a) + "}";
}
std::string vec_json(double x, double y, double z) {
  return "{\"x\":" + n(x) + ",\"y\":" + n(y) + ",\"z\":" + n(z) + "}";
}
std::string pose_json(double x, double y, double z, double yaw) {
  return "{\"position\":" + vec_json(x, y, z) +
         ",\"orientation\":{\"x\":0,\"y\":0,\"z\":" + n(std::sin(yaw / 2)) +
         ",\"w\":" + n(std::cos(yaw / 2)) + "}}";
}

// One entity's primitives, filled by kind.
struct Primitives {
  std::vector<std::string> arrows, cubes, spheres, cylinders, lines, texts;
};

std::string cube(double x, double y, double z, double yaw, double sx, double sy, double sz, Color c) {
  return "{\"pose\":" + pose_json(x, y, z, yaw) + ",\"size\":" + vec_json(sx, sy, sz) +
         ",\"color\":" + color_json(c) + "}";
}
std::string cylinder(double x, double y, double z, double d, double h, Color c) {
  return "{\"pose\":" + pose_json(x, y, z, 0) + ",\"size\":" + vec_json(d, d, h) +
         ",\"bottom_scale\":1,\"top_scale\":1,\"color\":" + color_json(c) + "}";
}
std::string sphere(double x, double y, double z, double d, Color c) {
  return "{\"pose\":" + pose_json(x, y, z, 0) + ",\"size\":" + vec_json(d, d, d) +
         ",\"color\":" + color_json(c) + "}";
}
std::string arrow(double x, double y, double z, double yaw, double length, Color c) {
  return "{\"pose\":" + pose_json(x, y, z, yaw) + ",\"shaft_length\":" + n(length * 0.7) +
         ",\"shaft_diameter\":" + n(length * 0.12) + ",\"head_length\":" + n(length * 0.3) +
         ",\"head_diameter\":" + n(length * 0.3) + ",\"color\":" + color_json(c) + "}";
}
// type: 0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST.
std::string line(int type, const std::vector<std::array<double, 3>>& points, double thickness, Color c) {
  std::string pts;
  for (const auto& p : points) pts += (pts.empty() ? "" : ",") + vec_json(p[0], p[1], p[2]);
  return "{\"type\":" + std::to_string(type) + ",\"pose\":" + pose_json(0, 0, 0, 0) +
         ",\"thickness\":" + n(thickness) + ",\"scale_invariant\":false,\"points\":[" + pts +
         "],\"color\":" + color_json(c) + ",\"colors\":[],\"indices\":[]}";
}
std::string text(double x, double y, double z, const std::string& s, Color c) {
  return "{\"pose\":" + pose_json(x, y, z, 0) +
         ",\"billboard\":true,\"font_size\":14,\"scale_invariant\":true," + "\"color\":" + color_json(c) +
         ",\"text\":" + json_string(s) + "}";
}

std::string join(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i == 0 ? "" : ",") + items[i];
  return s + "]";
}

std::string entity(const std::string& id, std::int64_t stamp_ns, const Primitives& p,
                   const std::vector<std::pair<std::string, std::string>>& metadata = {}) {
  std::string meta;
  for (const auto& [k, v] : metadata)
    meta += (meta.empty() ? "" : ",") + ("{\"key\":" + json_string(k) + ",\"value\":" + json_string(v) + "}");
  return "{\"timestamp\":" + time_json(stamp_ns) + ",\"frame_id\":" + json_string(kFrame) +
         ",\"id\":" + json_string(id) +
         ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[" + meta + "]" +
         ",\"arrows\":" + join(p.arrows) + ",\"cubes\":" + join(p.cubes) + ",\"spheres\":" + join(p.spheres) +
         ",\"cylinders\":" + join(p.cylinders) + ",\"lines\":" + join(p.lines) + ",\"triangles\":[]" +
         ",\"texts\":" + join(p.texts) + ",\"models\":[]}";
}

constexpr Color kWallColor{0.55, 0.55, 0.6, 1.0};
constexpr Color kObstacleColor{0.85, 0.55, 0.2, 1.0};
constexpr Color kMovingColor{0.9, 0.3, 0.2, 1.0};
constexpr Color kDoorColor{0.8, 0.1, 0.1, 0.8};
constexpr Color kRobotColor{0.2, 0.45, 0.9, 1.0};
constexpr Color kArmColor{0.3, 0.7, 0.4, 1.0};
constexpr Color kPlanColor{0.1, 0.8, 0.3, 1.0};
constexpr Color kGoalColor{0.95, 0.8, 0.1, 0.9};
constexpr Color kTextColor{1, 1, 1, 1};

std::string base64(const std::uint8_t* data, std::size_t size) {
  static constexpr char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b0 = data[i];
    const std::uint32_t b1 = i + 1 < size ? data[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < size ? data[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out.push_back(kTable[(v >> 18) & 63]);
    out.push_back(kTable[(v >> 12) & 63]);
    out.push_back(i + 1 < size ? kTable[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < size ? kTable[v & 63] : '=');
  }
  return out;
}

double length_of(const YAML::Node& node, const char* key, double fallback) {
  const auto v = node[key];
  return v ? v.as<double>() : fallback;
}

}  // namespace

// ---- walls from a scenario or world file

std::vector<Wall> load_walls(const std::filesystem::path& file) {
  auto fail = [&](const std::string& what) { return std::runtime_error(file.string() + ": " + what); };
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw fail(e.what());
  }
  if (!root.IsMap()) throw fail("not a scenario or world (a YAML mapping)");
  YAML::Node world = root;
  std::filesystem::path where = file;
  if (const auto w = root["world"]) {
    if (w.IsScalar()) return load_walls(file.parent_path() / w.as<std::string>());
    if (!w.IsMap()) throw fail("world: neither a mapping nor a file name");
    world = w;
  }
  std::vector<Wall> walls;
  try {
    const double thickness = length_of(world, "wall_thickness_m", 0.1);
    const double height = length_of(world, "wall_height_m", 1.0);
    const auto list = world["walls"];
    if (!list) return walls;
    if (!list.IsSequence()) throw fail("walls: not a list");
    for (const auto& item : list) {
      Wall w;
      w.id = item["id"] ? item["id"].as<std::string>() : "wall" + std::to_string(walls.size() + 1);
      const auto from = item["from"], to = item["to"];
      if (!from || !to || !from.IsSequence() || !to.IsSequence() || from.size() != 2 || to.size() != 2)
        throw fail("wall '" + w.id + "': from and to must be [x, y]");
      w.x0 = from[0].as<double>();
      w.y0 = from[1].as<double>();
      w.x1 = to[0].as<double>();
      w.y1 = to[1].as<double>();
      w.thickness_m = length_of(item, "thickness_m", thickness);
      w.height_m = length_of(item, "height_m", height);
      walls.push_back(w);
    }
  } catch (const YAML::Exception& e) {
    throw fail(e.what());
  }
  return walls;
}

// ---- the scene

Scene::Scene(std::vector<Wall> walls) : walls_(std::move(walls)) {}

bool Scene::wants(std::string_view topic) {
  return topic == topics::kWorld.name || topic == topics::kRobotDescription.name ||
         topic == topics::kMobileState.name || topic == topics::kRangeScan.name ||
         topic == topics::kPlan.name || topic == topics::kLocalGoal.name ||
         topic == topics::kTopologicalMap.name || topic == topics::kArmState.name ||
         topic == topics::kMissionStatus.name;
}

Scene::Changed Scene::update(std::string_view topic, const Value& v) {
  Changed c;
  if (topic == topics::kWorld.name) {
    world_ = v;
    has_world_ = true;
    c.entities = {"obstacles", "gateways"};
  } else if (topic == topics::kRobotDescription.name) {
    const auto id = str(v.field("id"));
    if (str(v.field("kind")) == "ROBOT_ARM") {
      auto& a = arms_[id];
      a.base = {num(path(v, {"arm", "base", "x_m"})), num(path(v, {"arm", "base", "y_m"})),
                num(path(v, {"arm", "base", "theta_rad"}))};
      a.links.clear();
      if (const auto* l = path(v, {"arm", "link_length_m"})) {
        for (const auto& item : l->items) a.links.push_back(num(&item));
      }
      a.link_radius = num(path(v, {"arm", "link_radius_m"}), a.link_radius);
      a.link_z = num(path(v, {"arm", "link_z_m"}), a.link_z);
      c.entities = {"arm/" + id};
    } else {
      auto& r = robots_[id];
      r.radius = num(path(v, {"mobile", "footprint_radius_m"}), r.radius);
      r.height = num(path(v, {"mobile", "height_m"}), r.height);
      r.ring_radius = num(path(v, {"mobile", "sensors", "ring_radius_m"}), r.ring_radius);
      r.sensor_height = num(path(v, {"mobile", "sensors", "height_m"}), r.sensor_height);
      if (r.seen) c.entities = {"robot/" + id};
    }
  } else if (topic == topics::kMobileState.name) {
    const auto id = str(v.field("robot_id"));
    auto& r = robots_[id];
    r.pose = {num(path(v, {"pose", "x_m"})), num(path(v, {"pose", "y_m"})),
              num(path(v, {"pose", "theta_rad"}))};
    r.step = static_cast<std::uint64_t>(num(v.field("step")));
    r.seen = true;
    c.entities = {"robot/" + id};
    if (missions_.count(id) != 0) c.entities.push_back("mission/" + id);  // its text follows the robot
  } else if (topic == topics::kArmState.name) {
    const auto id = str(v.field("arm_id"));
    auto& a = arms_[id];
    a.joints.clear();
    if (const auto* q = v.field("joint_position_rad")) {
      for (const auto& item : q->items) a.joints.push_back(num(&item));
    }
    c.entities = {"arm/" + id};
  } else if (topic == topics::kRangeScan.name) {
    const auto id = str(v.field("robot_id"));
    const auto it = robots_.find(id);
    if (it == robots_.end() || !it->second.seen) return c;  // no pose yet to place the beams
    const auto& r = it->second;
    auto& pts = scans_[id].xyz;
    pts.clear();
    const double a0 = num(v.field("angle_min_rad")), da = num(v.field("angle_increment_rad"));
    if (const auto* ranges = v.field("ranges_m")) {
      for (std::size_t i = 0; i < ranges->items.size(); ++i) {
        const double range = num(&ranges->items[i]);
        if (!std::isfinite(range)) continue;  // no return within range_max
        const double a = r.pose.theta + a0 + da * static_cast<double>(i);
        const double d = r.ring_radius + range;
        pts.push_back(static_cast<float>(r.pose.x + d * std::cos(a)));
        pts.push_back(static_cast<float>(r.pose.y + d * std::sin(a)));
        pts.push_back(static_cast<float>(r.sensor_height));
      }
    }
    c.scan = true;
  } else if (topic == topics::kPlan.name) {
    const auto id = str(v.field("robot_id"));
    plans_[id] = v;
    c.entities = {"plan/" + id};
  } else if (topic == topics::kLocalGoal.name) {
    const auto id = str(v.field("robot_id"));
    goals_[id] = v;
    c.entities = {"goal/" + id};
  } else if (topic == topics::kMissionStatus.name) {
    const auto id = str(v.field("robot_id"));
    missions_[id] = v;
    c.entities = {"mission/" + id};
  } else if (topic == topics::kTopologicalMap.name) {
    sector_frames_.clear();
    if (const auto* sectors = v.field("sectors")) {
      for (const auto& s : sectors->items)
        sector_frames_[str(s.field("id"))] = {num(path(s, {"frame", "x_m"})), num(path(s, {"frame", "y_m"})),
                                              num(path(s, {"frame", "theta_rad"}))};
    }
    for (const auto& [robot, plan] : plans_) c.entities.push_back("plan/" + robot);
  }
  return c;
}

std::vector<std::string> Scene::all_ids() const {
  std::vector<std::string> ids;
  if (!walls_.empty()) ids.emplace_back("walls");
  if (has_world_) ids.insert(ids.end(), {"obstacles", "gateways"});
  for (const auto& [id, r] : robots_)
    if (r.seen) ids.push_back("robot/" + id);
  for (const auto& [id, a] : arms_)
    if (!a.joints.empty()) ids.push_back("arm/" + id);
  for (const auto& [id, p] : plans_) ids.push_back("plan/" + id);
  for (const auto& [id, g] : goals_) ids.push_back("goal/" + id);
  for (const auto& [id, m] : missions_) ids.push_back("mission/" + id);
  return ids;
}

std::string Scene::entity_json(const std::string& id, std::int64_t stamp_ns) const {
  Primitives p;
  std::vector<std::pair<std::string, std::string>> metadata;
  if (id == "walls") {
    for (const auto& w : walls_) {
      const double dx = w.x1 - w.x0, dy = w.y1 - w.y0;
      p.cubes.push_back(cube((w.x0 + w.x1) / 2, (w.y0 + w.y1) / 2, w.height_m / 2, std::atan2(dy, dx),
                             std::hypot(dx, dy) + w.thickness_m, w.thickness_m, w.height_m, kWallColor));
    }
  } else if (id == "obstacles" && has_world_) {
    if (const auto* obstacles = world_.field("obstacles")) {
      for (const auto& o : obstacles->items) {
        const double x = num(path(o, {"pose", "x_m"})), y = num(path(o, {"pose", "y_m"}));
        const double yaw = num(path(o, {"pose", "theta_rad"})), h = num(o.field("height_m"));
        const Color color = flag(o.field("moving")) ? kMovingColor : kObstacleColor;
        const auto shape = str(o.field("shape"));
        if (shape == "SHAPE_BOX") {
          p.cubes.push_back(
              cube(x, y, h / 2, yaw, num(o.field("size_x_m")), num(o.field("size_y_m")), h, color));
        } else if (shape == "SHAPE_CYLINDER") {
          p.cylinders.push_back(cylinder(x, y, h / 2, 2 * num(o.field("radius_m")), h, color));
        } else if (const auto* polygon = o.field("polygon")) {
          // A prism drawn as its outline at the floor and at the top, and its edges.
          std::vector<std::array<double, 3>> bottom, top, edges;
          for (const auto& v : polygon->items) {
            const double px = num(v.field("x_m")), py = num(v.field("y_m"));
            const double wx = x + px * std::cos(yaw) - py * std::sin(yaw);
            const double wy = y + px * std::sin(yaw) + py * std::cos(yaw);
            bottom.push_back({wx, wy, 0.0});
            top.push_back({wx, wy, h});
            edges.push_back({wx, wy, 0.0});
            edges.push_back({wx, wy, h});
          }
          p.lines.push_back(line(1, bottom, 0.03, color));
          p.lines.push_back(line(1, top, 0.03, color));
          p.lines.push_back(line(2, edges, 0.03, color));
        }
      }
    }
  } else if (id == "gateways" && has_world_) {
    if (const auto* gateways = world_.field("gateways")) {
      for (const auto& g : gateways->items) {
        if (flag(g.field("open"))) continue;  // an open gateway is a gap in the wall
        const double yaw = num(path(g, {"pose", "theta_rad"}));
        p.cubes.push_back(cube(num(path(g, {"pose", "x_m"})), num(path(g, {"pose", "y_m"})), 0.5, yaw,
                               num(g.field("width_m")), 0.12, 1.0, kDoorColor));
      }
    }
  } else if (id.rfind("robot/", 0) == 0) {
    const auto it = robots_.find(id.substr(6));
    if (it != robots_.end()) {
      const auto& r = it->second;
      p.cylinders.push_back(cylinder(r.pose.x, r.pose.y, r.height / 2, 2 * r.radius, r.height, kRobotColor));
      p.arrows.push_back(
          arrow(r.pose.x, r.pose.y, r.height + 0.05, r.pose.theta, 1.5 * r.radius, kTextColor));
      p.texts.push_back(text(r.pose.x, r.pose.y, r.height + 0.3, it->first, kTextColor));
      metadata = {{"step", std::to_string(r.step)}};
    }
  } else if (id.rfind("arm/", 0) == 0) {
    const auto it = arms_.find(id.substr(4));
    if (it != arms_.end()) {
      const auto& a = it->second;
      // Joint j turns link j relative to link j-1, joint 1 relative to the base's theta.
      double x = a.base.x, y = a.base.y, phi = a.base.theta;
      p.cylinders.push_back(cylinder(x, y, a.link_z / 2, 4 * a.link_radius, a.link_z, kArmColor));
      for (std::size_t j = 0; j < a.links.size() && j < a.joints.size(); ++j) {
        phi += a.joints[j];
        const double l = a.links[j];
        const double nx = x + l * std::cos(phi), ny = y + l * std::sin(phi);
        p.cubes.push_back(cube((x + nx) / 2, (y + ny) / 2, a.link_z, phi, l, 2 * a.link_radius,
                               2 * a.link_radius, kArmColor));
        p.spheres.push_back(sphere(nx, ny, a.link_z, 2 * a.link_radius, kTextColor));
        x = nx;
        y = ny;
      }
    }
  } else if (id.rfind("plan/", 0) == 0) {
    const auto it = plans_.find(id.substr(5));
    if (it != plans_.end()) {
      // Each step's target is in its sector's frame; steps whose sector the
      // map has not named (no map yet) are left out.
      std::vector<std::array<double, 3>> points;
      if (const auto rit = robots_.find(it->first); rit != robots_.end() && rit->second.seen)
        points.push_back({rit->second.pose.x, rit->second.pose.y, 0.05});
      if (const auto* steps = it->second.field("steps")) {
        for (const auto& s : steps->items) {
          const auto f = sector_frames_.find(str(s.field("sector")));
          if (f == sector_frames_.end()) continue;
          const double tx = num(path(s, {"target", "x_m"})), ty = num(path(s, {"target", "y_m"}));
          const auto& fr = f->second;
          const double wx = fr.x + tx * std::cos(fr.theta) - ty * std::sin(fr.theta);
          const double wy = fr.y + tx * std::sin(fr.theta) + ty * std::cos(fr.theta);
          points.push_back({wx, wy, 0.05});
          p.texts.push_back(text(wx, wy, 0.3, str(s.field("object_id")), kPlanColor));
        }
      }
      if (points.size() >= 2) p.lines.push_back(line(0, points, 0.05, kPlanColor));
    }
  } else if (id.rfind("goal/", 0) == 0) {
    const auto it = goals_.find(id.substr(5));
    if (it != goals_.end() && flag(it->second.field("active"))) {
      const double tol = num(it->second.field("tolerance_m"), 0.1);
      p.spheres.push_back(sphere(num(path(it->second, {"position", "x_m"})),
                                 num(path(it->second, {"position", "y_m"})), 0.05, 2 * tol, kGoalColor));
    }
  } else if (id.rfind("mission/", 0) == 0) {
    const auto it = missions_.find(id.substr(8));
    if (it != missions_.end()) {
      const auto& m = it->second;
      auto state = str(m.field("state"));
      if (state.rfind("MISSION_", 0) == 0) state = state.substr(8);
      const auto step = std::to_string(static_cast<long long>(num(m.field("current_step"))));
      const auto steps = std::to_string(static_cast<long long>(num(m.field("step_count"))));
      const auto reason = str(m.field("reason"));
      metadata = {{"robot", it->first},
                  {"state", state},
                  {"step", step},
                  {"steps", steps},
                  {"sector", str(m.field("current_sector"))},
                  {"reason", reason}};
      // Above the robot when its pose is known, else at the origin.
      double x = 0, y = 0, z = 1.2;
      if (const auto r = robots_.find(it->first); r != robots_.end() && r->second.seen) {
        x = r->second.pose.x;
        y = r->second.pose.y;
        z = r->second.height + 0.7;
      }
      p.texts.push_back(text(
          x, y, z, state + " " + step + "/" + steps + (reason.empty() ? "" : ": " + reason), kPlanColor));
    }
  }
  return entity(id, stamp_ns, p, metadata);
}

std::string Scene::scene_update_json(const std::vector<std::string>& ids, std::int64_t stamp_ns) const {
  std::string s = "{\"deletions\":[],\"entities\":[";
  for (std::size_t i = 0; i < ids.size(); ++i) s += (i == 0 ? "" : ",") + entity_json(ids[i], stamp_ns);
  return s + "]}";
}

std::string Scene::full_scene_json(std::int64_t stamp_ns) const {
  return scene_update_json(all_ids(), stamp_ns);
}

// FLOAT32 fields are little-endian (the schema says so); the host is too.
static_assert(std::endian::native == std::endian::little);

std::string Scene::scan_json(std::int64_t stamp_ns) const {
  std::vector<std::uint8_t> data;
  for (const auto& [id, scan] : scans_) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(scan.xyz.data());
    data.insert(data.end(), bytes, bytes + scan.xyz.size() * sizeof(float));
  }
  return "{\"timestamp\":" + time_json(stamp_ns) + ",\"frame_id\":" + json_string(kFrame) +
         ",\"pose\":" + pose_json(0, 0, 0, 0) +
         ",\"point_stride\":12,\"fields\":[{\"name\":\"x\",\"offset\":0,\"type\":7},"
         "{\"name\":\"y\",\"offset\":4,\"type\":7},{\"name\":\"z\",\"offset\":8,\"type\":7}],\"data\":" +
         json_string(base64(data.data(), data.size())) + "}";
}

}  // namespace fzm::logger::foxglove
