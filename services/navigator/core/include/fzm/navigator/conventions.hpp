#pragma once
/// @file
/// Angles and signs: the one place where the project's frames (REP-103,
/// counter-clockwise positive) meet the chapter's quantities.
///
///  - alpha: the robot's direction of travel, world frame, CCW from +x
///    (MobileState.pose.theta_rad).
///  - beta: the bearing of the straight line from the robot to the goal,
///    world frame, CCW from +x: atan2(goal.y - y, goal.x - x).
///  - theta = alpha - beta, wrapped to (-pi, pi] (the chapter's theta_j,
///    §4.1). theta > 0: the robot points to the LEFT of the goal line, so
///    the goal lies to its right and it must turn clockwise; theta < 0: the
///    goal lies to the left. theta is minus the goal's bearing in the robot
///    frame.
///  - gamma: the angle of the nearest obstacle in the robot frame, measured
///    from the direction of travel, CCW positive (the scan's own angle):
///    +pi/2 is "far_left", -pi/2 "far_right".
///  - delta_theta (steering output): change of heading this step, CCW
///    positive, as DriveCommand.delta_heading_rad.
///  - delta_v (velocity output): change of speed this step (m/s), as
///    DriveCommand.delta_speed_mps.
///
/// The shipped controllers (config/controllers/) take theta and gamma with
/// these signs, so the only conversion is theta = alpha - beta here; units
/// (degrees or radians) are converted by the controller bindings.
///
/// wrap_angle() and deg2rad()/rad2deg() are the shared ones of
/// fzm/geometry/angle.hpp; only the chapter's quantities live here.

#include "fzm/geometry/angle.hpp"

namespace fzm::navigator {

/// The chapter's theta_j = alpha_j - beta_j, wrapped to (-pi, pi].
inline double goal_angle(double alpha_heading, double beta_goal_bearing) noexcept {
  return geometry::wrap_angle(alpha_heading - beta_goal_bearing);
}

/// The goal's bearing in the robot frame (CCW positive): -theta.
inline double goal_bearing_in_robot_frame(double theta) noexcept {
  return -theta;
}

}  // namespace fzm::navigator
