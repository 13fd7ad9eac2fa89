#pragma once
/// @file
/// Whose fault was a collision? Every collision of a benchmark run is
/// classified from ground truth (docs/navigator.md, "Collision classes"):
///
/// - **unavoidable**: a moving obstacle hit the robot and no motion within
///   the robot's limits, begun when the mover first came within the ring's
///   range, would have kept clear of it (escape_possible());
/// - **at fault**: the robot touched a static body (wall, obstacle, door,
///   another robot), or it was moving toward the mover when they touched;
/// - **not at fault**: a mover hit the robot while it stood still or backed
///   away, though an escape was possible (the navigator did not yield).
///
/// The escape test is generous to the mover's side of the ledger on
/// purpose: it ignores static bodies (an escape through a box counts as an
/// escape) and gives a unicycle the omni robot's freedom, so "unavoidable"
/// is a lower bound and no avoidable collision is excused.

#include <cstddef>
#include <vector>

#include "fzm/geometry/vec2.hpp"

namespace fzm::navigator::collision {

enum class CollisionClass { kAtFault, kNotAtFault, kUnavoidable };
const char* to_string(CollisionClass c);

struct RobotLimits {
  double radius_m = 0.35;
  double max_speed_mps = 0.6;
  double max_accel_mps2 = 1.0;
  double sensor_range_m = 5.0;  ///< the ring's range beyond its radius
};

/// Ground truth of one robot and one mover, one sample per step, `dt_s`
/// apart (index = step).
struct MotionHistory {
  double dt_s = 0.05;
  std::vector<geometry::Vec2> robot_position;
  std::vector<geometry::Vec2> robot_velocity;
  std::vector<geometry::Vec2> mover_position;
  double mover_radius_m = 0.25;
};

struct EscapeOptions {
  double lookback_s = 10.0;      ///< the escape starts at most this long before the collision
  double horizon_after_s = 2.0;  ///< and must keep clear this long after it
  int directions = 32;           ///< full-speed escapes tried, besides braking
};

/// The step the escape would start from: the first of the stretch of steps
/// ending at `step` in which the mover was within the robot's ring range
/// (gap between the footprints <= sensor_range_m), at most lookback_s back.
std::size_t warning_step(const MotionHistory& h, std::size_t step, const RobotLimits& limits,
                         const EscapeOptions& options = {});

/// Could the robot, from its state at warning_step(), have kept a positive
/// gap to the mover until horizon_after_s past `step`? Tried: braking to a
/// stop, and accelerating at max_accel_mps2 toward max_speed_mps in each of
/// `directions` directions (the velocity vector moving by at most a * dt per
/// step, as the omni robot's). The mover follows its recorded positions,
/// then its last velocity.
bool escape_possible(const MotionHistory& h, std::size_t step, const RobotLimits& limits,
                     const EscapeOptions& options = {});

/// The class of a collision with the mover at `step` (robot moving toward
/// the mover: velocity component along robot -> mover above 0.05 m/s).
CollisionClass classify_mover_collision(const MotionHistory& h, std::size_t step, const RobotLimits& limits,
                                        const EscapeOptions& options = {});

}  // namespace fzm::navigator::collision
