#include "fzm/planner/map.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <sstream>

#include "fzm/config/yaml.hpp"
#include "fzm/geometry/polygon.hpp"

namespace fzm::planner {

std::string_view to_string(SectorKind kind) {
  switch (kind) {
    case SectorKind::kRoom:
      return "room";
    case SectorKind::kCorridor:
      return "corridor";
    case SectorKind::kJunction:
      return "junction";
  }
  return "?";
}

std::string_view to_string(GatewayKind kind) {
  return kind == GatewayKind::kDoor ? "door" : "opening";
}

namespace {

// How far a gateway's centre may lie from its sector's outline, and how far
// inside the outline its inward heading must lead: catch frame mistakes.
constexpr double kGatewayOnOutlineTolerance = 0.25;
constexpr double kInwardProbe = 0.1;
// Every coordinate and size within 10 km, as the simulator's worlds (docs/sim.md).
constexpr double kMaxCoordinate_m = 10000.0;

using config::line_of;

// Walks the YAML tree, keeping the field path and the file for messages
// (the scalar conversions are common/config's, raising MapError).
class Parser {
 public:
  explicit Parser(std::string source) : reader_(std::move(source), &config::raise_as<MapError>) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& msg) const {
    reader_.fail(node, field, msg);
  }

  void expect_map(const YAML::Node& node, const std::string& field,
                  std::initializer_list<std::string_view> allowed) const {
    if (!node.IsMap()) fail(node, field, "expected a mapping");
    for (const auto& kv : node) {
      // A key that is not a name ({[a]: 1}) made as<std::string>() throw
      // YAML::TypedBadConversion out of the loader (found by fuzz_planner_map).
      if (!kv.first.IsScalar()) fail(kv.first, field, "expected a name as key");
      const std::string key = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        fail(kv.first, join(field, key), "unknown field (expected one of: " + list + ")");
      }
    }
  }

  YAML::Node require(const YAML::Node& parent, const std::string& field, const std::string& key) const {
    const YAML::Node child = parent[key];
    if (!child) fail(parent, join(field, key), "missing");
    return child;
  }

  double number(const YAML::Node& node, const std::string& field) const {
    return reader_.number(node, field);
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    return reader_.non_empty_text(node, field);
  }

  bool boolean(const YAML::Node& node, const std::string& field) const {
    try {
      return node.as<bool>();
    } catch (const YAML::BadConversion&) {
      fail(node, field, "expected true or false");
    }
  }

  // A coordinate or a size: |v| <= 10 km, the simulator's limit (docs/sim.md,
  // Limits), so a typo such as 6e6 for 6 is refused where it stands.
  double coordinate(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (!(std::abs(v) <= kMaxCoordinate_m))
      fail(node, field, "outside +-10000 m (the limits of docs/sim.md)");
    return v;
  }

  Vec2 point(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 2) fail(node, field, "expected a point [x, y]");
    return {coordinate(node[0], field + "[0]"), coordinate(node[1], field + "[1]")};
  }

  // Reads x, y and the optional theta_deg of a mapping (other keys are the caller's).
  Pose2 pose_fields(const YAML::Node& node, const std::string& field) const {
    Pose2 p;
    p.x = coordinate(require(node, field, "x"), join(field, "x"));
    p.y = coordinate(require(node, field, "y"), join(field, "y"));
    if (node["theta_deg"]) {
      const double deg = number(node["theta_deg"], join(field, "theta_deg"));
      if (!(std::abs(deg) <= 3600.0)) fail(node["theta_deg"], join(field, "theta_deg"), "outside +-3600 deg");
      p.theta = geometry::wrap_angle(geometry::deg2rad(deg));
    }
    return p;
  }

  static std::string join(const std::string& field, std::string_view key) {
    return config::join(field, std::string(key));
  }
  static std::string index(const std::string& field, std::size_t i) { return config::item(field, i); }

  TopologicalMap parse(const YAML::Node& root);

 private:
  void claim_id(const YAML::Node& node, const std::string& field, const std::string& id,
                std::string_view what) {
    if (id.find_first_of("/@, \t") != std::string::npos) {
      fail(node, field, "id '" + id + "' must not contain '/', '@', ',' or blanks");
    }
    const auto [it, inserted] = ids_.try_emplace(id, line_of(node), std::string(what));
    if (!inserted) {
      fail(node, field,
           "duplicate id '" + id + "' (already used by a " + it->second.second + " at line " +
               std::to_string(it->second.first) + ")");
    }
  }

  std::size_t sector_ref(const YAML::Node& node, const std::string& field,
                         const std::map<std::string, std::size_t>& sectors) const {
    const std::string id = text(node, field);
    const auto it = sectors.find(id);
    if (it == sectors.end()) fail(node, field, "no sector '" + id + "' in the map");
    return it->second;
  }

  config::Reader reader_;
  std::map<std::string, std::pair<int, std::string>> ids_;
};

Obstacle parse_obstacle(const Parser& p, const YAML::Node& node, const std::string& field) {
  p.expect_map(node, field, {"id", "shape", "x", "y", "theta_deg", "size", "radius"});
  Obstacle o;
  if (node["id"]) o.id = p.text(node["id"], Parser::join(field, "id"));
  const std::string shape = p.text(p.require(node, field, "shape"), Parser::join(field, "shape"));
  o.pose = p.pose_fields(node, field);
  if (shape == "box") {
    o.shape = Obstacle::Shape::kBox;
    o.size = p.point(p.require(node, field, "size"), Parser::join(field, "size"));
    if (o.size.x <= 0.0 || o.size.y <= 0.0)
      p.fail(node["size"], Parser::join(field, "size"), "must be positive");
    if (node["radius"]) p.fail(node["radius"], Parser::join(field, "radius"), "a box has no radius");
  } else if (shape == "circle") {
    o.shape = Obstacle::Shape::kCircle;
    o.radius = p.coordinate(p.require(node, field, "radius"), Parser::join(field, "radius"));
    if (o.radius <= 0.0) p.fail(node["radius"], Parser::join(field, "radius"), "must be positive");
    if (node["size"]) p.fail(node["size"], Parser::join(field, "size"), "a circle has no size");
  } else {
    p.fail(node["shape"], Parser::join(field, "shape"), "expected 'box' or 'circle', got '" + shape + "'");
  }
  return o;
}

TopologicalMap Parser::parse(const YAML::Node& root) {
  if (!root || root.IsNull()) fail(root, "", "the map is empty");
  expect_map(root, "", {"name", "sectors", "gateways", "places"});
  const std::string name = root["name"] ? text(root["name"], "name") : std::string("map");

  // Sectors.
  const YAML::Node sectors_node = require(root, "", "sectors");
  if (!sectors_node.IsSequence() || sectors_node.size() == 0) {
    fail(sectors_node, "sectors", "expected a non-empty list");
  }
  std::vector<Sector> sectors;
  std::map<std::string, std::size_t> sector_index;
  struct DefaultPlace {
    std::size_t sector;
    std::string field;
    YAML::Node node;
  };
  std::vector<DefaultPlace> default_places;  // resolved after the places
  for (std::size_t i = 0; i < sectors_node.size(); ++i) {
    const YAML::Node n = sectors_node[i];
    const std::string f = index("sectors", i);
    expect_map(n, f, {"id", "kind", "frame", "outline", "obstacles", "default_place"});
    Sector s;
    s.line = line_of(n);
    s.id = text(require(n, f, "id"), join(f, "id"));
    claim_id(n["id"], join(f, "id"), s.id, "sector");
    const std::string kind = text(require(n, f, "kind"), join(f, "kind"));
    if (kind == "room") {
      s.kind = SectorKind::kRoom;
    } else if (kind == "corridor") {
      s.kind = SectorKind::kCorridor;
    } else if (kind == "junction") {
      s.kind = SectorKind::kJunction;
    } else {
      fail(n["kind"], join(f, "kind"), "expected room, corridor or junction, got '" + kind + "'");
    }
    if (n["frame"]) {
      expect_map(n["frame"], join(f, "frame"), {"x", "y", "theta_deg"});
      s.frame = pose_fields(n["frame"], join(f, "frame"));
    }
    const YAML::Node outline = require(n, f, "outline");
    if (!outline.IsSequence() || outline.size() < 3) {
      fail(outline, join(f, "outline"), "expected at least 3 points [x, y]");
    }
    for (std::size_t k = 0; k < outline.size(); ++k) {
      s.outline.push_back(point(outline[k], index(join(f, "outline"), k)));
    }
    const double area = signed_area(s.outline);
    if (std::abs(area) < 1e-9) fail(outline, join(f, "outline"), "the outline has no area");
    if (area < 0.0) std::reverse(s.outline.begin(), s.outline.end());  // keep counter-clockwise
    if (const YAML::Node obs = n["obstacles"]) {
      if (!obs.IsSequence()) fail(obs, join(f, "obstacles"), "expected a list");
      for (std::size_t k = 0; k < obs.size(); ++k) {
        s.obstacles.push_back(parse_obstacle(*this, obs[k], index(join(f, "obstacles"), k)));
      }
    }
    if (n["default_place"])
      default_places.push_back({sectors.size(), join(f, "default_place"), n["default_place"]});
    sector_index.emplace(s.id, sectors.size());
    sectors.push_back(std::move(s));
  }

  // Gateways.
  std::vector<Gateway> gateways;
  if (const YAML::Node gws = root["gateways"]) {
    if (!gws.IsSequence()) fail(gws, "gateways", "expected a list");
    for (std::size_t i = 0; i < gws.size(); ++i) {
      const YAML::Node n = gws[i];
      const std::string f = index("gateways", i);
      expect_map(n, f, {"id", "kind", "width", "open", "sides"});
      Gateway g;
      g.line = line_of(n);
      g.id = text(require(n, f, "id"), join(f, "id"));
      claim_id(n["id"], join(f, "id"), g.id, "gateway");
      const std::string kind = text(require(n, f, "kind"), join(f, "kind"));
      if (kind == "door") {
        g.kind = GatewayKind::kDoor;
      } else if (kind == "opening") {
        g.kind = GatewayKind::kOpening;
      } else {
        fail(n["kind"], join(f, "kind"), "expected door or opening, got '" + kind + "'");
      }
      g.width_m = coordinate(require(n, f, "width"), join(f, "width"));
      if (g.width_m <= 0.0) fail(n["width"], join(f, "width"), "must be positive");
      if (n["open"]) g.open = boolean(n["open"], join(f, "open"));
      if (g.kind == GatewayKind::kOpening && !g.open) {
        fail(n["open"], join(f, "open"), "an opening is always open (make it a door to close it)");
      }
      const YAML::Node sides = require(n, f, "sides");
      if (!sides.IsSequence() || sides.size() != 2) fail(sides, join(f, "sides"), "expected exactly 2 sides");
      for (std::size_t k = 0; k < 2; ++k) {
        const YAML::Node sn = sides[k];
        const std::string sf = index(join(f, "sides"), k);
        expect_map(sn, sf, {"sector", "x", "y", "theta_deg"});
        GatewaySide& side = g.sides[k];
        side.sector = sector_ref(require(sn, sf, "sector"), join(sf, "sector"), sector_index);
        side.pose = pose_fields(sn, sf);
        const Sector& s = sectors[side.sector];
        const double off = distance_to_boundary(s.outline, side.pose.position());
        if (off > kGatewayOnOutlineTolerance) {
          std::ostringstream msg;
          msg << "the gateway centre lies " << off << " m from the outline of sector " << s.id
              << " (it must be on it, within " << kGatewayOnOutlineTolerance << " m)";
          fail(sn, sf, msg.str());
        }
        if (!point_in_polygon(side.pose.position() + kInwardProbe * geometry::heading(side.pose.theta),
                              s.outline)) {
          fail(sn, join(sf, "theta_deg"), "the heading must point into sector " + s.id);
        }
      }
      if (g.sides[0].sector == g.sides[1].sector) {
        fail(sides, join(f, "sides"), "both sides are in sector " + sectors[g.sides[0].sector].id);
      }
      for (const auto& side : g.sides) sectors[side.sector].gateways.push_back(gateways.size());
      gateways.push_back(std::move(g));
    }
  }

  // Places.
  std::vector<Place> places;
  std::map<std::string, std::size_t> place_index;
  if (const YAML::Node pls = root["places"]) {
    if (!pls.IsSequence()) fail(pls, "places", "expected a list");
    for (std::size_t i = 0; i < pls.size(); ++i) {
      const YAML::Node n = pls[i];
      const std::string f = index("places", i);
      expect_map(n, f, {"id", "sector", "x", "y", "theta_deg"});
      Place pl;
      pl.line = line_of(n);
      pl.id = text(require(n, f, "id"), join(f, "id"));
      claim_id(n["id"], join(f, "id"), pl.id, "place");
      pl.sector = sector_ref(require(n, f, "sector"), join(f, "sector"), sector_index);
      pl.pose = pose_fields(n, f);
      if (!point_in_polygon(pl.pose.position(), sectors[pl.sector].outline)) {
        fail(n, f, "the place lies outside the outline of sector " + sectors[pl.sector].id);
      }
      place_index.emplace(pl.id, places.size());
      places.push_back(std::move(pl));
    }
  }

  for (const auto& d : default_places) {
    const std::string id = text(d.node, d.field);
    const auto it = place_index.find(id);
    if (it == place_index.end()) fail(d.node, d.field, "no place '" + id + "' in the map");
    if (places[it->second].sector != d.sector) {
      fail(d.node, d.field, "place '" + id + "' is not in sector " + sectors[d.sector].id);
    }
    sectors[d.sector].default_place = it->second;
  }

  return TopologicalMap(name, std::move(sectors), std::move(gateways), std::move(places));
}

}  // namespace

std::optional<int> Gateway::side_in(std::size_t s) const {
  if (sides[0].sector == s) return 0;
  if (sides[1].sector == s) return 1;
  return std::nullopt;
}

TopologicalMap::TopologicalMap(std::string name, std::vector<Sector> sectors, std::vector<Gateway> gateways,
                               std::vector<Place> places)
    : name_(std::move(name)),
      sectors_(std::move(sectors)),
      gateways_(std::move(gateways)),
      places_(std::move(places)) {}

namespace {
template <class T>
std::optional<std::size_t> find_by_id(const std::vector<T>& items, std::string_view id) {
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (items[i].id == id) return i;
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::size_t> TopologicalMap::find_sector(std::string_view id) const {
  return find_by_id(sectors_, id);
}
std::optional<std::size_t> TopologicalMap::find_gateway(std::string_view id) const {
  return find_by_id(gateways_, id);
}
std::optional<std::size_t> TopologicalMap::find_place(std::string_view id) const {
  return find_by_id(places_, id);
}

Pose2 TopologicalMap::across(std::size_t gateway, int from_side, const Pose2& pose_in_from) const {
  // Gateway frame seen from a side: origin at the centre, x along that side's
  // inward normal. The two sides' gateway frames differ by a half turn.
  const Gateway& g = gateways_.at(gateway);
  const Pose2& from = g.sides.at(static_cast<std::size_t>(from_side)).pose;
  const Pose2& to = g.sides.at(static_cast<std::size_t>(1 - from_side)).pose;
  const Pose2 half_turn{0.0, 0.0, std::numbers::pi};
  return compose(compose(to, half_turn), compose(inverse(from), pose_in_from));
}

TopologicalMap parse_map(std::string_view yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = config::parse(yaml_text, source, "YAML syntax error: ");
  } catch (const config::ConfigError& e) {
    throw MapError(e.file(), e.line(), e.field(), e.problem());
  }
  return Parser(source).parse(root);
}

TopologicalMap load_map(const std::filesystem::path& file) {
  std::string text;
  try {
    text = config::read_text(file);
  } catch (const config::ConfigError& e) {
    throw MapError(e.file(), e.line(), e.field(), e.problem());
  }
  return parse_map(text, file.string());
}

}  // namespace fzm::planner
