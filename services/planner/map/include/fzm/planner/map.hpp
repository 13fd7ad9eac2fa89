#pragma once
// The topological map (chapter §4.3): sectors with their own local metric map
// and frame, gateways between two sectors with their pose in each sector's
// frame, and named places. Loaded from YAML (format: docs/planner.md).

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/config/error.hpp"
#include "fzm/geometry/pose2.hpp"

namespace fzm::planner {

// The plane types are the shared ones (common/geometry), named here for the
// planner's libraries: sector frames are geometry::Pose2 transforms.
using geometry::Pose2;
using geometry::Vec2;

enum class SectorKind { kRoom, kCorridor, kJunction };
enum class GatewayKind { kDoor, kOpening };

std::string_view to_string(SectorKind kind);
std::string_view to_string(GatewayKind kind);

/// A known obstacle of a sector's local metric map, in the sector frame.
struct Obstacle {
  enum class Shape { kBox, kCircle };
  std::string id;  ///< may be empty
  Shape shape = Shape::kBox;
  Pose2 pose;           ///< centre and rotation of a box; centre of a circle
  Vec2 size;            ///< box extents along its own x and y (m)
  double radius = 0.0;  ///< circle radius (m)
};

struct Sector {
  std::string id;
  SectorKind kind = SectorKind::kRoom;
  Pose2 frame;                ///< the frame's pose in the map's reference: informative only
  std::vector<Vec2> outline;  ///< free-space polygon (counter-clockwise), sector frame
  std::vector<Obstacle> obstacles;
  std::optional<std::size_t> default_place;  ///< index into places, for requests naming the sector
  std::vector<std::size_t> gateways;         ///< indices of the gateways touching this sector
  int line = 0;                              ///< line in the map file, for messages
};

/// One side of a gateway: the sector and the gateway's pose in that sector's
/// frame. The pose's heading points INTO the sector (the inward normal).
struct GatewaySide {
  std::size_t sector = 0;
  Pose2 pose;
};

struct Gateway {
  std::string id;
  GatewayKind kind = GatewayKind::kDoor;
  double width_m = 0.0;
  bool open = true;
  /// Two sides, or three for a door whose far face opens onto two sectors
  /// at once (docs/planner.md, "A door onto two sectors"): sides[0] is then
  /// the near face, alone on its side of the wall, and sides[1] and sides[2]
  /// are the same place of the far face, seen from each of its two sectors.
  std::vector<GatewaySide> sides;
  int line = 0;

  /// The side lying in sector s, if any.
  std::optional<int> side_in(std::size_t s) const;
  /// Whether sides a and b are joined by a crossing: a two-sided gateway's
  /// two sides; a three-sided door's near face and either far side (the
  /// two far sides are one place of the floor, not a crossing).
  bool crosses(int a, int b) const { return a != b && (sides.size() == 2 || a == 0 || b == 0); }
};

struct Place {
  std::string id;
  std::size_t sector = 0;
  Pose2 pose;  ///< where the robot goes, sector frame; heading = facing direction
  int line = 0;
};

/// Bad map file: names the file, the line and the field.
class MapError : public config::ConfigError {
 public:
  using ConfigError::ConfigError;
};

/// An immutable, validated topological map. All ids (sectors, gateways,
/// places) share one namespace and are unique.
class TopologicalMap {
 public:
  TopologicalMap(std::string name, std::vector<Sector> sectors, std::vector<Gateway> gateways,
                 std::vector<Place> places);

  const std::string& name() const { return name_; }
  const std::vector<Sector>& sectors() const { return sectors_; }
  const std::vector<Gateway>& gateways() const { return gateways_; }
  const std::vector<Place>& places() const { return places_; }

  std::optional<std::size_t> find_sector(std::string_view id) const;
  std::optional<std::size_t> find_gateway(std::string_view id) const;
  std::optional<std::size_t> find_place(std::string_view id) const;

  /// Maps a pose in the frame of gateway g's side `from_side` sector into the
  /// frame of its other sector (the frame change at a gateway). For a
  /// three-sided door `from_side` must be a far side (the other is then the near one).
  Pose2 across(std::size_t gateway, int from_side, const Pose2& pose_in_from) const;
  /// The same into the frame of side `to_side`'s sector (any two sides of a gateway).
  Pose2 across(std::size_t gateway, int from_side, int to_side, const Pose2& pose_in_from) const;

 private:
  std::string name_;
  std::vector<Sector> sectors_;
  std::vector<Gateway> gateways_;
  std::vector<Place> places_;
};

/// Parses map YAML text; `source` names it in error messages. Throws MapError.
TopologicalMap parse_map(std::string_view yaml_text, const std::string& source);

/// Loads a map file. Throws MapError (also when the file cannot be read).
TopologicalMap load_map(const std::filesystem::path& file);

}  // namespace fzm::planner
