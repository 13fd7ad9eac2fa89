#pragma once
// What the world loader and the scenario loader share (private to
// fzm_sim_core): a mapping of a world or scenario file, which is
// config::MapReader (unknown keys refused, "file:line: field: problem"
// errors) plus the simulator's value types: points, poses, lists.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "fzm/config/yaml.hpp"
#include "fzm/geometry/geometry.hpp"
#include "fzm/sim/loader.hpp"

namespace fzm::sim::detail {

class Map : public config::MapReader {
 public:
  Map(const config::Reader& reader, const YAML::Node& node, std::string path)
      : MapReader(reader, node, std::move(path)) {}

  template <class T>
  T req(const std::string& key) {
    return as<T>(get(key), field(key));
  }
  template <class T>
  T opt(const std::string& key, T fallback) {
    if (!has(key)) return fallback;
    return as<T>(node()[key], field(key));
  }

  template <class T>
  T as(const YAML::Node& n, const std::string& f) const;

  // `v`, the value of `key`, unless it exceeds `limit` (one of the limits of
  // world.hpp): "must be <= 10000 m (the limits of docs/sim.md)".
  double up_to(const std::string& key, double v, double limit, const std::string& unit) const {
    if (!(v <= limit)) fail(at(key), field(key), "must be <= " + limit_text(limit, unit));
    return v;
  }
  // > 0 and <= limit; `fallback` when absent.
  double positive_up_to(const std::string& key, double fallback, double limit, const std::string& unit) {
    return up_to(key, positive(key, fallback), limit, unit);
  }
  double positive_up_to(const std::string& key, double limit, const std::string& unit) {
    return up_to(key, positive(key), limit, unit);
  }
  double non_negative_up_to(const std::string& key, double fallback, double limit, const std::string& unit) {
    return up_to(key, non_negative(key, fallback), limit, unit);
  }
  // A length: > 0 and <= kMaxLength_m.
  double length(const std::string& key) { return positive_up_to(key, kMaxLength_m, "m"); }
  double length(const std::string& key, double fallback) {
    return positive_up_to(key, fallback, kMaxLength_m, "m");
  }

  static std::string limit_text(double limit, const std::string& unit) {
    std::string n = std::to_string(limit);
    n.erase(n.find_last_not_of('0') + 1);
    if (!n.empty() && n.back() == '.') n.pop_back();
    return n + (unit.empty() ? "" : " " + unit) + " (the limits of docs/sim.md)";
  }
};

template <>
inline double Map::as<double>(const YAML::Node& n, const std::string& f) const {
  return reader().number(n, f);
}
template <>
inline std::int64_t Map::as<std::int64_t>(const YAML::Node& n, const std::string& f) const {
  return reader().integer(n, f);
}
template <>
inline int Map::as<int>(const YAML::Node& n, const std::string& f) const {
  const auto v = as<std::int64_t>(n, f);
  if (v < -1000000000 || v > 1000000000) fail(n, f, "integer out of range");
  return static_cast<int>(v);
}
template <>
inline std::uint64_t Map::as<std::uint64_t>(const YAML::Node& n, const std::string& f) const {
  const auto v = as<std::int64_t>(n, f);
  if (v < 0) fail(n, f, "must be >= 0");
  return static_cast<std::uint64_t>(v);
}
// YAML's own spellings (true/false, yes/no, on/off): what world and
// scenario files have always accepted.
template <>
inline bool Map::as<bool>(const YAML::Node& n, const std::string& f) const {
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(n, f, "expected true or false");
  return v;
}
template <>
inline std::string Map::as<std::string>(const YAML::Node& n, const std::string& f) const {
  return reader().text(n, f);
}
template <>
inline std::vector<double> Map::as<std::vector<double>>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence()) fail(n, f, "expected a list of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(as<double>(n[i], config::item(f, i)));
  return out;
}
template <>
inline std::vector<std::string> Map::as<std::vector<std::string>>(const YAML::Node& n,
                                                                  const std::string& f) const {
  if (!n.IsSequence()) fail(n, f, "expected a list of strings");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(as<std::string>(n[i], config::item(f, i)));
  }
  return out;
}
// A coordinate (or a box's side): |v| <= kMaxCoordinate_m.
inline double coordinate(const Map& m, const YAML::Node& n, const std::string& f) {
  const double v = m.as<double>(n, f);
  if (!(std::abs(v) <= kMaxCoordinate_m)) m.fail(n, f, "outside +-" + Map::limit_text(kMaxCoordinate_m, "m"));
  return v;
}
template <>
inline Vec2 Map::as<Vec2>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence() || n.size() != 2) fail(n, f, "expected a point [x, y] in metres");
  return {coordinate(*this, n[0], f + "[0]"), coordinate(*this, n[1], f + "[1]")};
}
template <>
inline std::vector<Vec2> Map::as<std::vector<Vec2>>(const YAML::Node& n, const std::string& f) const {
  if (!n.IsSequence()) fail(n, f, "expected a list of points [x, y]");
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(as<Vec2>(n[i], config::item(f, i)));
  return out;
}
// A pose: {x, y, theta_deg} (theta_deg optional, default 0).
template <>
inline Pose2 Map::as<Pose2>(const YAML::Node& n, const std::string& f) const {
  Map m(reader(), n, f);
  const double x = coordinate(m, m.get("x"), m.field("x"));
  const double y = coordinate(m, m.get("y"), m.field("y"));
  const double theta_deg = m.opt<double>("theta_deg", 0.0);
  if (!(std::abs(theta_deg) <= kMaxAngle_deg))
    m.fail(m.at("theta_deg"), m.field("theta_deg"), "outside +-" + Map::limit_text(kMaxAngle_deg, "deg"));
  Pose2 p{x, y, geometry::deg2rad(theta_deg)};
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
    Map item(parent.reader(), list[i], config::item(parent.field(key), i));
    f(item);
    item.finish();
  }
}

inline void unique_id(Map& m, std::set<std::string>& seen, const std::string& id, const std::string& what) {
  if (id.empty()) m.fail(m.node()["id"], m.field("id"), "empty " + what + " id");
  if (!seen.insert(id).second)
    m.fail(m.node()["id"], m.field("id"), "duplicate " + what + " id '" + id + "'");
}

// One obstacle ({id, shape..., pose}), as a world file's obstacles are
// written (a scenario's add_obstacle event).
Obstacle read_world_obstacle(Map& m);

// The world in `root` (the file `file`; `path` is its field name: "" for a
// world file, "world" inside a scenario).
World parse_world(const YAML::Node& root, const std::string& file, const std::string& path);

// A wall as the box body the simulation makes of it.
Shape wall_shape(const Wall& wall);
Pose2 wall_pose(const Wall& wall);

// Why a robot or a goal cannot be at `p`: outside the walls' extent, inside
// a wall (gateways' gaps cut out) or a static obstacle; nullopt when it can.
std::optional<std::string> place_problem(const World& world, Vec2 p);

// Turns the common library's errors into the loader's own type.
template <class F>
auto as_load_error(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const LoadError&) {
    throw;
  } catch (const config::ConfigError& e) {
    throw LoadError(e.file(), e.line(), e.field(), e.problem());
  }
}

}  // namespace fzm::sim::detail
