#pragma once
// The geometric level's core (chapter §4.3): inside one sector, on its local
// metric map, a potential-field planner turns a plan step's target into a
// sequence of local sub-goals for the reactive level. Attraction pulls
// towards the target, repulsion pushes away from the sector's walls and known
// obstacles within an influence distance; when the descent stalls in a local
// minimum it escapes along a grid wavefront (breadth-first distance to the
// target over the free cells) until the way left is shorter than the straight
// distance from the minimum, then resumes the descent. All in the sector's frame.

#include <cstddef>
#include <string>
#include <vector>

#include "fzm/geometry/pose2.hpp"
#include "fzm/planner/map.hpp"

namespace fzm::planner {

struct Segment {
  Vec2 a;
  Vec2 b;
};

/// A sector's local metric map: its walls (the outline's edges with the
/// gateways' gaps cut out) and its known obstacles, in the sector frame.
struct LocalMap {
  std::vector<Vec2> outline;
  std::vector<Segment> walls;
  std::vector<Obstacle> obstacles;
};

LocalMap local_map(const TopologicalMap& map, std::size_t sector);

/// Distance from p to the nearest wall or obstacle (negative inside an
/// obstacle), and the unit vector pointing away from it.
struct Clearance {
  double distance_m;
  Vec2 away;
};
Clearance clearance(const LocalMap& map, Vec2 p);

struct PotentialFieldParams {
  double attraction = 1.0;         ///< gain of the (unit, conic) attraction
  double repulsion = 0.4;          ///< gain of the repulsion k (1/d - 1/d0) / d^2
  double influence_m = 1.0;        ///< d0: obstacles farther than this do not repel
  double robot_radius_m = 0.35;    ///< distances are measured from the robot's rim
  double step_m = 0.05;            ///< descent step
  double subgoal_spacing_m = 1.0;  ///< path length between sub-goals
  double goal_tolerance_m = 0.1;
  int stall_steps = 40;            ///< a local minimum: no progress over this many steps...
  double stall_progress_m = 0.15;  ///< ...of at least this much towards the target
  double grid_m = 0.1;             ///< wavefront grid resolution
  int max_steps = 5000;
};

struct SubgoalPlan {
  bool reached = false;
  std::vector<Vec2> subgoals;  ///< ends with the target when reached
  std::vector<Vec2> path;      ///< every descent step, for plots and tests
  int escapes = 0;             ///< wavefront escapes from local minima
  std::string reason;          ///< why not reached
};

/// Plans sub-goals from start to target inside the sector described by `map`.
/// Throws std::invalid_argument on non-positive parameters.
SubgoalPlan plan_subgoals(const LocalMap& map, Vec2 start, Vec2 target,
                          const PotentialFieldParams& params = {});

}  // namespace fzm::planner
