#pragma once
// The world as Foxglove's 3D panel draws it with no setup: one
// `foxglove.SceneUpdate` channel (JSON, the schema from Foxglove's own
// @foxglove/schemas) whose entities are the walls (read from the scenario
// or world file: no topic carries them), the obstacles and closed gateways
// (fzm/sim/world), each robot (fzm/mobile/state and its description), each
// arm (fzm/arm/state and its description), each robot's plan and local goal
// (fzm/mission/plan through the sector frames of fzm/map/topological,
// fzm/nav/local_goal), each robot's mission status (fzm/mission/status: a
// text above the robot, the fields also as the entity's metadata); and one `foxglove.PointCloud` channel with
// the latest scan of every robot as points in the world frame. Everything is in frame "world" (the
// simulator's, z up, metres). No DDS: samples come in as decoded values (fzm::logger::decode_cdr).

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/logger/cdr.hpp"

namespace fzm::logger::foxglove {

inline constexpr const char* kSceneTopic = "foxglove/scene";
inline constexpr const char* kScanTopic = "foxglove/scan";
inline constexpr const char* kFrame = "world";

struct Wall {
  std::string id;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double thickness_m = 0.1;
  double height_m = 1.0;
};

// The walls of a scenario file (its `world:` inline or the file it names)
// or of a world file, with the simulator's defaults (docs/sim.md). Throws
// std::runtime_error naming the file on what it cannot read.
std::vector<Wall> load_walls(const std::filesystem::path& file);

class Scene {
 public:
  explicit Scene(std::vector<Wall> walls = {});

  // Whether samples of `topic` change the scene (the rest need not be decoded).
  static bool wants(std::string_view topic);

  struct Changed {
    std::vector<std::string> entities;  // ids of the entities to send again
    bool scan = false;                  // the point cloud changed
  };
  // Takes one decoded sample of `topic`.
  Changed update(std::string_view topic, const Value& sample);

  // A SceneUpdate holding these entities (as they are now), stamped `stamp_ns`.
  std::string scene_update_json(const std::vector<std::string>& ids, std::int64_t stamp_ns) const;
  // Every entity: what a client that just subscribed is sent first.
  std::string full_scene_json(std::int64_t stamp_ns) const;
  // The latest scan of every robot, as a PointCloud (FLOAT32 x, y, z).
  std::string scan_json(std::int64_t stamp_ns) const;
  bool has_scan() const { return !scans_.empty(); }

 private:
  struct Pose {
    double x = 0, y = 0, theta = 0;
  };
  struct Robot {
    Pose pose;
    std::uint64_t step = 0;  // of the latest state (the entity's metadata "step")
    bool seen = false;
    double radius = 0.35, height = 0.6;
    double ring_radius = 0.0, sensor_height = 0.3;
  };
  struct Arm {
    std::vector<double> joints;
    Pose base;
    std::vector<double> links;
    double link_radius = 0.05, link_z = 0.2;
  };
  struct ScanPoints {
    std::vector<float> xyz;
  };
  std::string entity_json(const std::string& id, std::int64_t stamp_ns) const;
  std::vector<std::string> all_ids() const;

  std::vector<Wall> walls_;
  Value world_;  // the latest fzm/sim/world sample (kInt kind: none yet)
  bool has_world_ = false;
  std::map<std::string, Robot> robots_;
  std::map<std::string, Arm> arms_;
  std::map<std::string, Value> plans_;         // by robot
  std::map<std::string, Value> goals_;         // by robot
  std::map<std::string, Value> missions_;      // fzm/mission/status, by robot
  std::map<std::string, Pose> sector_frames_;  // fzm/map/topological
  std::map<std::string, ScanPoints> scans_;    // by robot, world frame
};

}  // namespace fzm::logger::foxglove
