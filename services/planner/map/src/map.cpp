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

using config::item;
using config::line_of;
using config::MapReader;

// Walks the YAML tree, keeping the field path and the file for messages:
// common/config's Reader (scalars, raising MapError) and MapReader (each
// mapping's keys checked up front, "missing" for a required one).
class Parser {
 public:
  explicit Parser(std::string source) : reader_(std::move(source), &config::raise_as<MapError>) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& msg) const {
    reader_.fail(node, field, msg);
  }

  // A mapping of these keys only (unknown key, duplicate key, a key that is
  // not a name refused at its line).
  MapReader map(const YAML::Node& node, const std::string& field,
                std::initializer_list<std::string_view> allowed) const {
    return MapReader(reader_, node, field, allowed);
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
  Pose2 pose_fields(MapReader& m) const {
    Pose2 p;
    p.x = coordinate(m.get("x"), m.field("x"));
    p.y = coordinate(m.get("y"), m.field("y"));
    if (const YAML::Node n = m.find("theta_deg")) {
      const double deg = number(n, m.field("theta_deg"));
      if (!(std::abs(deg) <= 3600.0)) fail(n, m.field("theta_deg"), "outside +-3600 deg");
      p.theta = geometry::wrap_angle(geometry::deg2rad(deg));
    }
    return p;
  }

  YAML::Node parse_text(std::string_view text) const { return reader_.parse(text, "YAML syntax error: "); }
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

  // The id of a sector, a gateway or a place (required).
  std::string id_of(MapReader& m, std::string_view what) {
    const YAML::Node n = m.get("id");
    const std::string id = text(n, m.field("id"));
    claim_id(n, m.field("id"), id, what);
    return id;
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
  MapReader m = p.map(node, field, {"id", "shape", "x", "y", "theta_deg", "size", "radius"});
  Obstacle o;
  if (const YAML::Node id = m.find("id")) o.id = p.text(id, m.field("id"));
  const std::string shape = p.text(m.get("shape"), m.field("shape"));
  o.pose = p.pose_fields(m);
  const YAML::Node size = m.find("size"), radius = m.find("radius");
  if (shape == "box") {
    o.shape = Obstacle::Shape::kBox;
    o.size = p.point(m.get("size"), m.field("size"));
    if (o.size.x <= 0.0 || o.size.y <= 0.0) p.fail(size, m.field("size"), "must be positive");
    if (radius) p.fail(radius, m.field("radius"), "a box has no radius");
  } else if (shape == "circle") {
    o.shape = Obstacle::Shape::kCircle;
    o.radius = p.coordinate(m.get("radius"), m.field("radius"));
    if (o.radius <= 0.0) p.fail(radius, m.field("radius"), "must be positive");
    if (size) p.fail(size, m.field("size"), "a circle has no size");
  } else {
    p.fail(m.at("shape"), m.field("shape"), "expected 'box' or 'circle', got '" + shape + "'");
  }
  return o;
}

TopologicalMap Parser::parse(const YAML::Node& root) {
  if (!root || root.IsNull()) fail(root, "", "the map is empty");
  MapReader top = map(root, "", {"name", "sectors", "gateways", "places"});
  const YAML::Node name_node = top.find("name");
  const std::string name = name_node ? text(name_node, "name") : std::string("map");

  // Sectors.
  const YAML::Node sectors_node = top.get("sectors");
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
    MapReader m =
        map(n, item("sectors", i), {"id", "kind", "frame", "outline", "obstacles", "default_place"});
    Sector s;
    s.line = line_of(n);
    s.id = id_of(m, "sector");
    const std::string kind = text(m.get("kind"), m.field("kind"));
    if (kind == "room") {
      s.kind = SectorKind::kRoom;
    } else if (kind == "corridor") {
      s.kind = SectorKind::kCorridor;
    } else if (kind == "junction") {
      s.kind = SectorKind::kJunction;
    } else {
      fail(m.at("kind"), m.field("kind"), "expected room, corridor or junction, got '" + kind + "'");
    }
    if (const YAML::Node frame = m.find("frame")) {
      MapReader fm = map(frame, m.field("frame"), {"x", "y", "theta_deg"});
      s.frame = pose_fields(fm);
    }
    const YAML::Node outline = m.get("outline");
    const std::string fo = m.field("outline");
    if (!outline.IsSequence() || outline.size() < 3) fail(outline, fo, "expected at least 3 points [x, y]");
    for (std::size_t k = 0; k < outline.size(); ++k) s.outline.push_back(point(outline[k], item(fo, k)));
    const double area = signed_area(s.outline);
    if (std::abs(area) < 1e-9) fail(outline, fo, "the outline has no area");
    if (area < 0.0) std::reverse(s.outline.begin(), s.outline.end());  // keep counter-clockwise
    if (const YAML::Node obs = m.find("obstacles")) {
      if (!obs.IsSequence()) fail(obs, m.field("obstacles"), "expected a list");
      for (std::size_t k = 0; k < obs.size(); ++k) {
        s.obstacles.push_back(parse_obstacle(*this, obs[k], item(m.field("obstacles"), k)));
      }
    }
    if (const YAML::Node dp = m.find("default_place")) {
      default_places.push_back({sectors.size(), m.field("default_place"), dp});
    }
    sector_index.emplace(s.id, sectors.size());
    sectors.push_back(std::move(s));
  }

  // Gateways.
  std::vector<Gateway> gateways;
  if (const YAML::Node gws = top.find("gateways")) {
    if (!gws.IsSequence()) fail(gws, "gateways", "expected a list");
    for (std::size_t i = 0; i < gws.size(); ++i) {
      const YAML::Node n = gws[i];
      MapReader m = map(n, item("gateways", i), {"id", "kind", "width", "open", "sides"});
      Gateway g;
      g.line = line_of(n);
      g.id = id_of(m, "gateway");
      const std::string kind = text(m.get("kind"), m.field("kind"));
      if (kind == "door") {
        g.kind = GatewayKind::kDoor;
      } else if (kind == "opening") {
        g.kind = GatewayKind::kOpening;
      } else {
        fail(m.at("kind"), m.field("kind"), "expected door or opening, got '" + kind + "'");
      }
      g.width_m = coordinate(m.get("width"), m.field("width"));
      if (g.width_m <= 0.0) fail(m.at("width"), m.field("width"), "must be positive");
      if (const YAML::Node open = m.find("open")) g.open = boolean(open, m.field("open"));
      if (g.kind == GatewayKind::kOpening && !g.open) {
        fail(m.at("open"), m.field("open"), "an opening is always open (make it a door to close it)");
      }
      const YAML::Node sides = m.get("sides");
      if (!sides.IsSequence() || sides.size() < 2 || sides.size() > 3) {
        fail(sides, m.field("sides"), "expected 2 sides (or 3 for a door onto two sectors)");
      }
      if (sides.size() == 3 && g.kind != GatewayKind::kDoor) {
        fail(sides, m.field("sides"), "only a door may have 3 sides (a near face and a far face onto two sectors)");
      }
      g.sides.resize(sides.size());
      for (std::size_t k = 0; k < sides.size(); ++k) {
        const YAML::Node sn = sides[k];
        MapReader sm = map(sn, item(m.field("sides"), k), {"sector", "x", "y", "theta_deg"});
        GatewaySide& side = g.sides[k];
        side.sector = sector_ref(sm.get("sector"), sm.field("sector"), sector_index);
        side.pose = pose_fields(sm);
        const Sector& s = sectors[side.sector];
        const double off = distance_to_boundary(s.outline, side.pose.position());
        if (off > kGatewayOnOutlineTolerance) {
          std::ostringstream msg;
          msg << "the gateway centre lies " << off << " m from the outline of sector " << s.id
              << " (it must be on it, within " << kGatewayOnOutlineTolerance << " m)";
          fail(sn, sm.path(), msg.str());
        }
        for (std::size_t j = 0; j < k; ++j) {
          if (g.sides[j].sector == side.sector) {
            fail(sides, m.field("sides"), (sides.size() == 2 ? "both sides are in sector " : "two sides are in sector ") + s.id);
          }
        }
      }
      const auto probe_inside = [&](const GatewaySide& side) {
        const Vec2 probe = side.pose.position() + kInwardProbe * geometry::heading(side.pose.theta);
        return point_in_polygon(probe, sectors[side.sector].outline);
      };
      for (std::size_t k = 0; k < g.sides.size(); ++k) {
        const GatewaySide& side = g.sides[k];
        bool inside = probe_inside(side);
        // A far face onto two sectors: its centre is where they meet, so the
        // heading may point into the other one (the far sides are one
        // gateway frame: the same probe, seen from the other sector).
        if (!inside && g.sides.size() == 3 && k > 0) inside = probe_inside(g.sides[3 - k]);
        if (!inside) {
          const MapReader sm = map(sides[k], item(m.field("sides"), k), {"sector", "x", "y", "theta_deg"});
          fail(sides[k], sm.field("theta_deg"),
               "the heading must point into sector " + sectors[side.sector].id +
                   (g.sides.size() == 3 && k > 0 ? " (or " + sectors[g.sides[3 - k].sector].id + ")" : ""));
        }
      }
      for (const auto& side : g.sides) sectors[side.sector].gateways.push_back(gateways.size());
      gateways.push_back(std::move(g));
    }
  }

  // Places.
  std::vector<Place> places;
  std::map<std::string, std::size_t> place_index;
  if (const YAML::Node pls = top.find("places")) {
    if (!pls.IsSequence()) fail(pls, "places", "expected a list");
    for (std::size_t i = 0; i < pls.size(); ++i) {
      const YAML::Node n = pls[i];
      MapReader m = map(n, item("places", i), {"id", "sector", "x", "y", "theta_deg"});
      Place pl;
      pl.line = line_of(n);
      pl.id = id_of(m, "place");
      pl.sector = sector_ref(m.get("sector"), m.field("sector"), sector_index);
      pl.pose = pose_fields(m);
      if (!point_in_polygon(pl.pose.position(), sectors[pl.sector].outline)) {
        fail(n, m.path(), "the place lies outside the outline of sector " + sectors[pl.sector].id);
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
  for (std::size_t k = 0; k < sides.size(); ++k) {
    if (sides[k].sector == s) return static_cast<int>(k);
  }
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
  if (g.sides.size() == 3 && from_side == 0) {
    throw std::logic_error("TopologicalMap::across: gateway " + g.id + " has two far sides: name the one");
  }
  return across(gateway, from_side, from_side == 0 ? 1 : 0, pose_in_from);
}

Pose2 TopologicalMap::across(std::size_t gateway, int from_side, int to_side, const Pose2& pose_in_from) const {
  const Gateway& g = gateways_.at(gateway);
  const Pose2& from = g.sides.at(static_cast<std::size_t>(from_side)).pose;
  const Pose2& to = g.sides.at(static_cast<std::size_t>(to_side)).pose;
  // The far sides of a three-sided door are one gateway frame (no half turn between them).
  const bool opposite = g.crosses(from_side, to_side);
  const Pose2 turn{0.0, 0.0, opposite ? std::numbers::pi : 0.0};
  return compose(compose(to, turn), compose(inverse(from), pose_in_from));
}

TopologicalMap parse_map(std::string_view yaml_text, const std::string& source) {
  Parser parser(source);
  return parser.parse(parser.parse_text(yaml_text));
}

TopologicalMap load_map(const std::filesystem::path& file) {
  return parse_map(config::read_text_as<MapError>(file), file.string());
}

}  // namespace fzm::planner
