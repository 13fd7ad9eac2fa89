#include "fzm/navigator/behavior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

void BehaviorRegistry::add(const std::string& id, Factory factory) {
  if (!factories_.emplace(id, std::move(factory)).second) {
    throw std::invalid_argument("behaviour id '" + id + "' registered twice");
  }
}

std::vector<std::string> BehaviorRegistry::ids() const {
  std::vector<std::string> out;
  for (const auto& [id, f] : factories_) out.push_back(id);
  return out;
}

std::unique_ptr<Behavior> BehaviorRegistry::create(const std::string& id, const BehaviorContext& context,
                                                   const std::string& field) const {
  const auto it = factories_.find(id);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& k : ids()) known += (known.empty() ? "" : ", ") + k;
    throw ParamError(context.params.source, 0, field,
                     "unknown behaviour '" + id + "' (known: " + known + ")");
  }
  return it->second(context);
}

BehaviorRegistry default_registry() {
  BehaviorRegistry r;
  r.add_type<FuzzySeek>("fuzzy");
  r.add_type<WallFollow>("wall_follow");
  return r;
}

// ---------------------------------------------------------------- FuzzySeek

FuzzySeek::FuzzySeek(const BehaviorContext& c)
    : commit_(c.params.commit),
      steering_(c.controllers.steering),
      velocity_(c.controllers.velocity),
      mode_(c.params.speed_mode),
      constant_speed_(c.params.constant_speed_mps),
      far_distance_steering_(
          c.params.no_obstacle_distance_m.value_or(c.controllers.steering.distance_far_m())),
      far_distance_velocity_(
          c.params.no_obstacle_distance_m.value_or(c.controllers.velocity.distance_far_m())),
      far_angle_(c.params.no_obstacle_angle_rad),
      creep_speed_(c.params.creep_speed_mps),
      creep_clearance_(c.params.creep_clearance_m),
      offset_(c.params.distance_offset_m) {}

void FuzzySeek::activate(const Perception& /*p*/) noexcept {
  committed_ = 0;
}

Motion FuzzySeek::compute(const Perception& p) noexcept {
  Motion m;
  // "If no obstacle is detected inside the scan area, the fuzzy unit is
  // informed of an obstacle in the far distance" (§4.1).
  const double d = p.nearest.detected ? p.nearest.distance_m + offset_ : far_distance_steering_;
  const double gamma = p.nearest.detected ? p.nearest.angle_rad : far_angle_;
  m.delta_heading_rad = steering_.delta_heading(d, p.theta_rad, gamma);
  if (commit_.enabled) {
    // Blocked: an obstacle close in the frontal sector; or halted with one
    // close anywhere, turning in place, when the nearest of two obstacles
    // on either side alternates from step to step as the ring turns.
    const bool close = p.nearest.detected && p.nearest.distance_m <= commit_.distance_m;
    const bool ahead = std::abs(p.nearest.angle_rad) <= commit_.sector_rad / 2;
    const bool halted = std::abs(p.speed_mps) < commit_.halted_speed_mps;
    const bool blocking = close && (ahead || halted);
    if (!blocking) {
      committed_ = 0;
    } else if (std::isfinite(m.delta_heading_rad)) {
      if (committed_ == 0 && std::abs(m.delta_heading_rad) >= commit_.min_turn_rad) {
        committed_ = m.delta_heading_rad > 0 ? 1 : -1;
      }
      // The controller's magnitude, the committed direction.
      if (committed_ * m.delta_heading_rad < 0) m.delta_heading_rad = -m.delta_heading_rad;
    }
  }
  if (mode_ == SpeedMode::kConstant) {
    m.delta_speed_mps = std::min(constant_speed_, p.max_speed_mps) - p.speed_mps;
    return m;
  }
  const double dv_obstacle =
      p.nearest_front.detected ? p.nearest_front.distance_m + offset_ : far_distance_velocity_;
  m.delta_speed_mps = velocity_.delta_speed(dv_obstacle, p.goal_distance_m, p.dt_s);
  // The velocity rules slow the robot to a halt near the goal and near
  // obstacles; at a halt only turning remains, and turning changes neither
  // input, so a halted robot would stay halted short of its goal. A small
  // creep speed while the way ahead is clear avoids that dead end.
  const double front =
      p.nearest_front.detected ? p.nearest_front.distance_m : std::numeric_limits<double>::infinity();
  if (std::isfinite(m.delta_speed_mps) && p.speed_mps + m.delta_speed_mps < creep_speed_ &&
      front > creep_clearance_) {
    m.delta_speed_mps = creep_speed_ - p.speed_mps;
  }
  return m;
}

// --------------------------------------------------------------- WallFollow

WallFollow::WallFollow(const BehaviorContext& c) : params_(c.params.escape), side_(c.params.escape.side) {}

void WallFollow::activate(const Perception& p) noexcept {
  hit_distance_ = p.goal_distance_m;
}

Motion WallFollow::compute(const Perception& p) noexcept {
  Motion m;
  if (p.scan == nullptr) return m;
  const double s = static_cast<double>(side_);
  const NearestObstacle wall = nearest_obstacle(*p.scan, params_.follow_radius_m);
  const double front = min_range_in_sector(*p.scan, 0.0, deg2rad(30.0));
  if (!wall.detected) {
    // Lost the wall (past a convex corner): arc back towards its side.
    m.delta_heading_rad = s * std::numbers::pi / 4.0;
  } else {
    // Put the obstacle abeam on the chosen side (gamma = s * 90 deg), and
    // correct the clearance: too far -> turn towards it, too close -> away.
    const double abeam_error = wrap_angle(wall.angle_rad - s * std::numbers::pi / 2.0);
    m.delta_heading_rad = abeam_error + s * params_.gain_per_m * (wall.distance_m - params_.wall_distance_m);
  }
  double v = std::min(params_.speed_mps, p.max_speed_mps);
  if (front < params_.wall_distance_m) {
    v = 0.0;  // blocked ahead: turn in place
  } else if (front < 2.0 * params_.wall_distance_m) {
    v *= (front - params_.wall_distance_m) / params_.wall_distance_m;
  }
  m.delta_speed_mps = v - p.speed_mps;
  return m;
}

bool WallFollow::done(const Perception& p) const noexcept {
  if (!(p.goal_distance_m < hit_distance_ - params_.leave_margin_m)) return false;
  if (p.scan == nullptr) return true;
  // The goal's direction must be free up to the goal (or the follow radius).
  const double bearing = goal_bearing_in_robot_frame(p.theta_rad);
  const double free = min_range_in_sector(*p.scan, bearing, deg2rad(25.0));
  return free > std::min(p.goal_distance_m, params_.follow_radius_m);
}

}  // namespace fzm::navigator
