#pragma once
/// @file
/// A mobile-run figure scene built from the topics' samples, in whatever
/// order they arrive (live from DDS, as `fzm run --figure` does, or read back
/// from a recording, as `fzm plot` does). Not thread-safe: the caller
/// serialises add() calls.
///
///   fzm::figures::MobileRunBuilder run;
///   run.set_robot("r1", 0.35);                 // radius: not on the wire
///   run.set_goal("r1", {10.5, 5}, 0.3);
///   run.add(world_sample); run.add(state_sample); run.add(collision_event);
///   fzm::figures::write_png(run.scene("robuter_a"), "run.png");

#include <map>
#include <optional>
#include <string>

#include "fzm/figures/mobile.hpp"
#include "fzm/msg/mission.h"
#include "fzm/msg/mobile.h"
#include "fzm/msg/sim.h"

namespace fzm::figures {

/// An obstacle's footprint in the world (cylinder: circle; box, polygon: polygon).
Shape footprint(const msg::Obstacle& o);
/// "wall/..." → wall, "gateway/..." → a closed door's leaf, else an obstacle.
BodyKind body_kind(const std::string& id);

class MobileRunBuilder {
 public:
  void set_robot(const std::string& robot_id, double radius_m);
  void set_goal(const std::string& robot_id, Point goal, double tolerance_m);
  /// Static bodies and gateways: the newest sample wins (the world at the
  /// end of the run); moving obstacles: one footprint per sample's step.
  void add(const msg::WorldObstacles& world);
  /// One sample per step and robot (a step the simulator sent again replaces the first).
  void add(const msg::MobileState& state);
  void add(const msg::CollisionEvent& event);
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
    double radius_m = 0.35;
    std::optional<Point> goal;
    double tolerance_m = 0.0;
    std::map<std::uint64_t, PathSample> samples;  // by step
  };
  std::map<std::string, Robot> robots_;
  std::uint64_t world_step_ = 0;
  bool have_world_ = false;
  std::vector<Body> bodies_;
  std::map<std::string, Gateway> gateways_;
  std::map<std::string, std::map<std::uint64_t, Shape>> moving_;  // id -> step -> footprint
  std::vector<Point> collisions_;
  std::optional<msg::TopologicalMap> map_;
  std::map<std::string, std::map<std::uint32_t, msg::Plan>> plans_;  // robot -> revision -> plan
};

}  // namespace fzm::figures
