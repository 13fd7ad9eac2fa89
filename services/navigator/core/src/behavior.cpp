#include "fzm/navigator/behavior.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "fzm/navigator/conventions.hpp"
#include "fzm/navigator/planned_escape.hpp"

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
  r.add_type<PlannedEscape>("plan");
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
  double dv_obstacle =
      p.nearest_front.detected ? p.nearest_front.distance_m + offset_ : far_distance_velocity_;
  // Tracking (the project's extension, docs/navigator.md): Table 3's rules
  // fed where the nearest mover will be, not where it is.
  dv_obstacle = std::min(dv_obstacle, p.predicted_front_m + offset_);
  m.delta_speed_mps = velocity_.delta_speed(dv_obstacle, p.goal_distance_m, p.dt_s);
  // The velocity rules slow the robot to a halt near the goal and near
  // obstacles; at a halt only turning remains, and turning changes neither
  // input, so a halted robot would stay halted short of its goal. A small
  // creep speed while the way ahead is clear avoids that dead end.
  const double front = std::min(
      p.nearest_front.detected ? p.nearest_front.distance_m : std::numeric_limits<double>::infinity(),
      p.predicted_front_m);
  if (std::isfinite(m.delta_speed_mps) && p.speed_mps + m.delta_speed_mps < creep_speed_ &&
      front > creep_clearance_) {
    m.delta_speed_mps = creep_speed_ - p.speed_mps;
  }
  return m;
}

Motion drive_towards(double direction_rad, double v_max, const Perception& p, const FreeRunGeometry& body,
                     double stop_margin_m, int& turn_sign) noexcept {
  constexpr double kInPlaceTurn = std::numbers::pi / 3.0;  // beyond 60 deg: mostly turning, slow
  constexpr double kBrakeMps2 = 0.4;                       // assumed deceleration for the speed cap
  double dir = direction_rad;
  if (std::abs(dir) > kInPlaceTurn) {
    if (turn_sign == 0) turn_sign = dir > 0 ? 1 : -1;
    if (turn_sign * dir < 0) dir = turn_sign * (2.0 * std::numbers::pi - std::abs(dir));
  } else {
    turn_sign = 0;
  }
  Motion m;
  m.delta_heading_rad = dir;
  double v = v_max * std::max(0.0, std::cos(dir));
  if (p.scan != nullptr) {
    const double ahead = free_run(*p.scan, body, 0.0, 2.0);
    v = std::min(v, std::sqrt(2.0 * kBrakeMps2 * std::max(0.0, ahead - stop_margin_m)));
  }
  m.delta_speed_mps = v - p.speed_mps;
  return m;
}

// --------------------------------------------------------------- WallFollow

namespace {

constexpr double kSweepStep = std::numbers::pi / 18.0;  // 10 deg
constexpr int kSweepSteps = 30;                         // 300 deg: all but the boundary's own sector
constexpr double kStopMarginM = 0.05;
constexpr int kComfortSpread = 9;  // sweep steps: 90 deg

}  // namespace

WallFollow::WallFollow(const BehaviorContext& c)
    : params_(c.params.escape),
      follow_{c.params.footprint_radius_m, c.params.footprint_radius_m + c.params.escape.pass_clearance_m,
              0.9},
      comfort_{c.params.footprint_radius_m, c.params.footprint_radius_m + c.params.escape.wall_distance_m,
               0.9},
      leave_{c.params.footprint_radius_m, c.params.footprint_radius_m + 0.5 * c.params.escape.wall_distance_m,
             0.9},
      side_(c.params.escape.side != 0 ? c.params.escape.side : 1) {
  // Neighbouring returns closer than the footprint grown on both sides
  // cannot be passed between: join them.
  follow_.join_m = 2.0 * follow_.half_width_m;
  comfort_.join_m = 2.0 * follow_.half_width_m;
  leave_.join_m = 2.0 * leave_.half_width_m;
}

int WallFollow::side_towards_free_space(const Perception& p) const noexcept {
  if (p.scan == nullptr) return 1;
  const double goal = goal_bearing_in_robot_frame(p.theta_rad);
  for (int k = 0; k <= 18; ++k) {
    for (int sign : {+1, -1}) {
      if (k == 0 && sign < 0) continue;
      const double dir = goal + sign * k * kSweepStep;
      if (free_run(*p.scan, follow_, dir, params_.look_ahead_m) >= params_.look_ahead_m) {
        // Free to the left of the goal's bearing (or on it): pass with the
        // obstacle on the right.
        return sign > 0 ? -1 : 1;
      }
    }
  }
  return 1;
}

void WallFollow::activate(const Perception& p) noexcept {
  hit_distance_ = p.goal_distance_m;
  if (flip_next_) {
    side_ = -side_;
    flip_next_ = false;
  } else if (params_.side == 0) {
    side_ = side_towards_free_space(p);
  } else {
    side_ = params_.side;
  }
  // Stuck again near where an earlier escape (for this goal) began: that
  // side led back here, take the other.
  if (params_.hit_memory_m > 0.0) {
    for (std::size_t k = 0; k < hits_.size(); ++k) {
      const Hit& h = hits_[(hit_next_ + hits_.size() - 1 - k) % hits_.size()];  // newest first
      if (h.side != 0 && h.goal_x == p.goal_x_m && h.goal_y == p.goal_y_m &&
          std::hypot(p.x_m - h.x, p.y_m - h.y) < params_.hit_memory_m) {
        side_ = -h.side;
        break;
      }
    }
    hits_[hit_next_] = {p.x_m, p.y_m, p.goal_x_m, p.goal_y_m, side_};
    hit_next_ = (hit_next_ + 1) % hits_.size();
  }
  turn_sign_ = 0;
  stall_x_ = p.x_m;
  stall_y_ = p.y_m;
  stall_t_ = p.time_s;
  start_x_ = last_x_ = p.x_m;
  start_y_ = last_y_ = p.y_m;
  travelled_ = 0.0;
}

Motion WallFollow::compute(const Perception& p) noexcept {
  Motion m;
  if (p.scan == nullptr) return m;
  // Round the boundary and back where the escape began: try the other way.
  if (std::hypot(p.x_m - stall_x_, p.y_m - stall_y_) >= params_.stall_distance_m) {
    stall_x_ = p.x_m;
    stall_y_ = p.y_m;
    stall_t_ = p.time_s;
  }
  travelled_ += std::hypot(p.x_m - last_x_, p.y_m - last_y_);
  last_x_ = p.x_m;
  last_y_ = p.y_m;
  if (travelled_ > 2.0 && std::hypot(p.x_m - start_x_, p.y_m - start_y_) < params_.loop_radius_m) {
    side_ = -side_;
    travelled_ = 0.0;
    start_x_ = p.x_m;
    start_y_ = p.y_m;
  }
  const double s = static_cast<double>(side_);
  // The boundary: the nearest return on the followed side (ahead of the
  // opposite beam by up to 30 deg) within the follow radius. None: the
  // boundary was lost past a convex corner: sweep from abeam-and-behind.
  const std::size_t n = p.scan->ranges_m.size();
  double wall_angle = s * 2.0 * std::numbers::pi / 3.0;
  double wall_range = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = usable_range(p.scan->ranges_m[i], p.scan->range_min_m);
    if (!(r <= params_.follow_radius_m) || !(r < wall_range)) continue;
    const double a = geometry::wrap_angle(p.scan->beam_angle_rad(i));
    if (s * a < -std::numbers::pi / 6.0) continue;
    wall_range = r;
    wall_angle = a;
  }
  // Sweep away from the boundary (clockwise when it is on the left) for the
  // first direction free for the look-ahead: with the footprint grown by
  // wall_distance_m (comfortable), and by pass_clearance_m (passable). The
  // comfortable one is taken unless it turns more than 90 deg further away
  // than the passable one: then a gap the robot fits through lies ahead.
  auto sweep = [&](const FreeRunGeometry& g) {
    for (int k = 1; k <= kSweepSteps; ++k) {
      if (free_run(*p.scan, g, geometry::wrap_angle(wall_angle - s * k * kSweepStep), params_.look_ahead_m) >=
          params_.look_ahead_m) {
        return k;
      }
    }
    return 0;
  };
  const int k_pass = sweep(follow_);
  const int k_comfort = k_pass ? sweep(comfort_) : 0;
  const bool found = k_pass != 0;
  const int k = k_comfort && k_comfort - k_pass <= kComfortSpread ? k_comfort : k_pass;
  double dir = geometry::wrap_angle(wall_angle - s * k * kSweepStep);
  const double v_max = std::min(params_.speed_mps, p.max_speed_mps);
  if (!found) {
    // Boxed in: turn in place away from the boundary.
    m.delta_heading_rad = turn_sign_ != 0 ? turn_sign_ * std::numbers::pi / 4.0 : -s * std::numbers::pi / 4.0;
    turn_sign_ = m.delta_heading_rad > 0 ? 1 : -1;
    m.delta_speed_mps = -p.speed_mps;
    return m;
  }
  const FreeRunGeometry body{follow_.ring_radius_m, follow_.ring_radius_m + kStopMarginM, follow_.join_m};
  return drive_towards(dir, v_max, p, body, kStopMarginM, turn_sign_);
}

bool WallFollow::failed(const Perception& p) const noexcept {
  return params_.stall_s > 0.0 && p.time_s - stall_t_ >= params_.stall_s;
}

bool WallFollow::done(const Perception& p) const noexcept {
  if (!(p.goal_distance_m < hit_distance_ - params_.leave_margin_m)) return false;
  if (p.scan == nullptr) return true;
  // The goal's direction must be free up to the goal (or the follow radius).
  const double need = std::min(p.goal_distance_m, params_.follow_radius_m);
  return free_run(*p.scan, leave_, goal_bearing_in_robot_frame(p.theta_rad), need) >= need;
}

}  // namespace fzm::navigator
