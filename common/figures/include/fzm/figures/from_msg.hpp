#pragma once
/// @file
/// Figure scenes built from the contract's messages. A mobile-run (and plan)
/// scene built from the topics' samples, in whatever
/// order they arrive (live from DDS, as `fzm run --figure` does, or read back
/// from a recording, as `fzm plot` does). Not thread-safe: the caller
/// serialises add() calls.
///
///   fzm::figures::MobileRunBuilder run;
///   run.add(description);                      // fzm/sim/robot_description: the radius
///   run.set_goal("r1", {10.5, 5}, 0.3);
///   run.add(world_sample); run.add(state_sample); run.add(collision_event);
///   fzm::figures::write_png(run.scene("robuter_a"), "run.png");

#include <map>
#include <optional>
#include <string>
#include <utility>

#include "fzm/figures/arm.hpp"
#include "fzm/figures/mobile.hpp"
#include "fzm/msg/description.h"
#include "fzm/msg/mission.h"
#include "fzm/msg/mobile.h"
#include "fzm/msg/sim.h"

namespace fzm::figures {

/// An obstacle's footprint in the world (cylinder: circle; box, polygon: polygon).
Shape footprint(const msg::Obstacle& o);
/// "wall/..." → wall, "gateway/..." → a closed door's leaf, else an obstacle.
BodyKind body_kind(const std::string& id);
/// The same footprint for an arm figure, holding from `step` (0 for a static obstacle).
ArmObstacle arm_obstacle(const msg::Obstacle& o, std::uint64_t step);
/// An arm's figure geometry from its robot description.
ArmGeometry arm_geometry(const msg::ArmDescription& arm);

class MobileRunBuilder {
 public:
  /// A robot's footprint radius; wins over its description's.
  void set_robot(const std::string& robot_id, double radius_m);
  /// A mobile robot's description gives its footprint radius (default
  /// 0.35 m without one); an arm's is ignored here.
  void add(const msg::RobotDescription& description);
  void set_goal(const std::string& robot_id, Point goal, double tolerance_m);
  /// Static bodies and gateways: the newest sample wins (the world at the
  /// end of the run); moving obstacles: one footprint per sample's step.
  void add(const msg::WorldObstacles& world);
  /// One sample per step and robot (a step the simulator sent again replaces the first).
  void add(const msg::MobileState& state);
  void add(const msg::CollisionEvent& event);
  /// A navigator's tracks: its moving ones, every `track_every` steps.
  void add(const msg::TrackedObstacles& tracks);
  static constexpr std::uint64_t track_every = 10;
  /// The topological map's sectors, placed in the world by their
  /// (informative) frames; the highest revision wins.
  void add(const msg::TopologicalMap& map);
  /// A robot's plan: every revision is kept (the last one is current); its
  /// step targets are placed by the map's sector frames when the scene is
  /// made (a target in a sector the map does not have is left out).
  void add(const msg::Plan& plan);
  /// A point of a sector's frame in the world.
  static Point to_world(const msg::Pose2D& frame, Point local);

  std::size_t states() const;
  MobileScene scene(const std::string& title, const std::string& caption = {}) const;

 private:
  struct Robot {
    std::optional<double> radius_m;  // set_robot()
    std::optional<Point> goal;
    double tolerance_m = 0.0;
    std::map<std::uint64_t, PathSample> samples;  // by step
  };
  std::map<std::string, Robot> robots_;
  std::map<std::string, double> described_radius_m_;  // from robot descriptions
  std::uint64_t world_step_ = 0;
  bool have_world_ = false;
  std::vector<Body> bodies_;
  std::map<std::string, Gateway> gateways_;
  std::map<std::string, std::map<std::uint64_t, Shape>> moving_;  // id -> step -> footprint
  std::vector<Point> collisions_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<TrackMark>> tracks_;  // (robot, step)
  std::optional<msg::TopologicalMap> map_;
  // robot -> (epoch, revision) -> plan: a restarted planner's revision 1
  // comes after, and does not replace, its predecessor's (docs/planner.md).
  std::map<std::string, std::map<std::pair<std::uint64_t, std::uint32_t>, msg::Plan>> plans_;
};

}  // namespace fzm::figures
