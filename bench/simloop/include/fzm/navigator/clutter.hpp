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
  double density = 0.10;          ///< fraction of the floor covered by static obstacles
  int moving = 0;                 ///< moving cylinders crossing the room
  double start_goal_min_m = 5.0;  ///< straight-line distance between start and goal, at least
  double free_radius_m = 0.9;     ///< start and goal this far (centre) from any obstacle
  double robot_radius_m = 0.35;
  /// The robot's drive: omni (the shipped Robuter, 1.0 m/s^2) or unicycle
  /// (0.5 m/s^2, 90 deg/s: the model before issue 18).
  sim::Kinematics kinematics = sim::Kinematics::kOmni;
};

struct Room {
  sim::Scenario scenario;   ///< one robot "r1" with a position goal
  double shortest_m = 0.0;  ///< reference path length (static obstacles)
  std::uint64_t seed = 0;
  int attempts = 0;  ///< layouts drawn until one had a path
};

/// A room for `seed`: boxes and cylinders placed at random until `density`
/// is reached, start and goal drawn in free space; layouts without a path
/// of width 2 * robot radius (+5 cm) are redrawn. Deterministic per seed.
Room make_room(const RoomSpec& spec, std::uint64_t seed);

/// Length of the shortest path from a to b for a disc of `radius_m` among
/// the static bodies of `scenario` (walls, obstacles), on a grid of `cell_m`
/// (8-connected, then shortened by line of sight); nullopt when none.
std::optional<double> shortest_path(const sim::Scenario& scenario, sim::Vec2 a, sim::Vec2 b, double radius_m,
                                    double cell_m = 0.05);

}  // namespace fzm::navigator::clutter
