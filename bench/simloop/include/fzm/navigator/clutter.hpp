#pragma once
/// @file
/// Seeded cluttered rooms for the navigation-quality benchmark, and the
/// reference path they are judged against: a grid search over the room
/// with obstacles grown by the robot's radius, shortened by line of sight.

#include <cstdint>
#include <optional>
#include <vector>

#include "fzm/sim/scenario.hpp"

namespace fzm::navigator::clutter {

struct RoomSpec {
  double width_m = 10.0;
  double height_m = 8.0;
  double density = 0.10;  ///< fraction of the floor covered by static obstacles
  int moving = 0;         ///< moving obstacles (of `mover_behavior`)
  /// scripted: cylinders back and forth across the room on straight lines
  /// (through whatever is in the way); pedestrian / distracted: walkers on
  /// planned routes that meet the robot's, crossing it and head-on in turn.
  sim::MoverBehavior mover_behavior = sim::MoverBehavior::kScripted;
  /// A wall across the room at mid-width with one 1.2 m door, start 2-3 m
  /// west of it and goal 2-3 m east, near the door's line (the way through
  /// kept clear of obstacles), and one scripted walker that comes along the
  /// wall, stands in the door for 5-10 s, leaves along the wall on the other
  /// side, and back (`moving` is then not used).
  bool doorway = false;
  double start_goal_min_m = 5.0;  ///< straight-line distance between start and goal, at least
  double free_radius_m = 0.9;     ///< start and goal this far (centre) from any obstacle
  double robot_radius_m = 0.35;
  /// The robot's drive: omni (the shipped Robuter, 1.0 m/s^2) or unicycle
  /// (0.5 m/s^2, 90 deg/s: the model before issue 18).
  sim::Kinematics kinematics = sim::Kinematics::kOmni;
};

/// The dense hall of issue 19: small sharp obstacles (boxes, some thin;
/// cylinders; triangles), far enough apart to pass between most of them.
struct HallSpec {
  double width_m = 14.0;
  double height_m = 10.0;
  int obstacles = 40;
  double size_min_m = 0.3;  ///< across (box side, cylinder and triangle's circle diameter)
  double size_max_m = 0.9;
  double spacing_m = 1.1;  ///< centres at least this far apart
  double start_goal_min_m = 6.0;
  double free_radius_m = 0.9;
  double robot_radius_m = 0.35;
  sim::Kinematics kinematics = sim::Kinematics::kOmni;
};

struct Room {
  sim::Scenario scenario;   ///< one robot "r1" with a position goal
  double shortest_m = 0.0;  ///< reference path length (static obstacles)
  std::uint64_t seed = 0;
  int attempts = 0;       ///< layouts drawn until one had a path
  bool reachable = true;  ///< the reference planner found a path (make_hall keeps rooms without one)
};

/// A room for `seed`: boxes and cylinders placed at random until `density`
/// is reached, start and goal drawn in free space; layouts without a path
/// of width 2 * robot radius (+5 cm) are redrawn. Deterministic per seed.
Room make_room(const RoomSpec& spec, std::uint64_t seed);

/// A dense hall for `seed` (HallSpec). Not redrawn when the goal cannot be
/// reached: `reachable` says so, and `shortest_m` is then the straight line.
Room make_hall(const HallSpec& spec, std::uint64_t seed);

/// The shortest path from a to b as a polyline (a first, b last): see
/// shortest_path; nullopt when none.
std::optional<std::vector<sim::Vec2>> shortest_route(const sim::Scenario& scenario, sim::Vec2 a, sim::Vec2 b,
                                                     double radius_m, double cell_m = 0.05);

/// Length of the shortest path from a to b for a disc of `radius_m` among
/// the static bodies of `scenario` (walls, obstacles), on a grid of `cell_m`
/// (8-connected, then shortened by line of sight); nullopt when none.
std::optional<double> shortest_path(const sim::Scenario& scenario, sim::Vec2 a, sim::Vec2 b, double radius_m,
                                    double cell_m = 0.05);

}  // namespace fzm::navigator::clutter
