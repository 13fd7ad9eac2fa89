#include "fzm/navigator/navigator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

std::string_view to_string(NavState state) noexcept {
  switch (state) {
    case NavState::kIdle:
      return "idle";
    case NavState::kMoving:
      return "moving";
    case NavState::kArrived:
      return "arrived";
    case NavState::kStuck:
      return "stuck";
    case NavState::kEscaping:
      return "escaping";
    case NavState::kStopped:
      return "stopped";
  }
  return "?";
}

// -------------------------------------------------------------- ScanReducer

void ScanReducer::prepare(const ScanView& scan) {
  const std::size_t n = scan.ranges_m.size();
  angle_.resize(n);
  front_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    angle_[i] = geometry::wrap_angle(scan.beam_angle_rad(i));
    front_[i] = std::abs(angle_[i]) <= half_front_ + 1e-12 ? 1 : 0;
  }
  cached_n_ = n;
  cached_min_ = scan.angle_min_rad;
  cached_inc_ = scan.angle_increment_rad;
}

ScanReducer::Result ScanReducer::reduce(const ScanView& scan) {
  const std::size_t n = scan.ranges_m.size();
  if (n != cached_n_ || scan.angle_min_rad != cached_min_ || scan.angle_increment_rad != cached_inc_) {
    prepare(scan);
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double best_all = kInf, best_front = kInf;
  std::size_t i_all = n, i_front = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = usable_range(scan.ranges_m[i], scan.range_min_m);
    if (r < best_all) {
      best_all = r;
      i_all = i;
    }
    if (front_[i] && r < best_front) {
      best_front = r;
      i_front = i;
    }
  }
  Result out;
  if (i_all < n && best_all <= radius_) out.all = {true, best_all, angle_[i_all], i_all};
  if (i_front < n && best_front <= radius_) out.front = {true, best_front, angle_[i_front], i_front};
  return out;
}

// ---------------------------------------------------------------- Navigator

double Navigator::predicted_front(const Perception& p) const noexcept {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (!threat_.found || !std::isfinite(threat_.predicted_distance_m)) return kInf;
  const double present = p.nearest_front.detected ? p.nearest_front.distance_m : kInf;
  if (!(threat_.predicted_distance_m < present)) return kInf;
  // Closing, and the closest approach (or the contact) ahead of the robot.
  const Eigen::Vector2d r0(threat_.position.x() - p.x_m, threat_.position.y() - p.y_m);
  const Eigen::Vector2d w =
      threat_.velocity - p.speed_mps * Eigen::Vector2d(std::cos(p.heading_rad), std::sin(p.heading_rad));
  const double w2 = w.squaredNorm();
  if (w2 <= 0.0 || r0.dot(w) >= 0.0) return kInf;
  const double horizon = params_.tracking.tracker.horizon_s;
  const double t = std::isfinite(threat_.time_to_collision_s) ? threat_.time_to_collision_s
                                                              : std::clamp(-r0.dot(w) / w2, 0.0, horizon);
  const Eigen::Vector2d at = r0 + w * t;
  const double bearing = geometry::wrap_angle(std::atan2(at.y(), at.x()) - p.heading_rad);
  return std::abs(bearing) <= std::numbers::pi / 2 ? threat_.predicted_distance_m : kInf;
}

std::optional<Motion> Navigator::yield(const Perception& p) noexcept {
  const TrackingParams& k = params_.tracking;
  // Where the mover goes whatever the robot does: its time to collision with
  // the robot at rest here, grown by a margin (a robot that moves aside
  // makes the time to collision with its own velocity infinite at once; a
  // yield decided on that would stop, and start again, every other step).
  constexpr double kYieldMarginM = 0.15;
  double ttc_at_rest = std::numeric_limits<double>::infinity();
  if (threat_.found) {
    RobotMotion here;
    here.x_m = p.x_m;
    here.y_m = p.y_m;
    here.radius_m = params_.footprint_radius_m + kYieldMarginM;
    ttc_at_rest =
        assess_point(here, threat_.position, threat_.velocity, k.tracker.horizon_s).time_to_collision_s;
  }
  const bool due = ttc_at_rest <= k.yield_ttc_s && std::abs(p.speed_mps) < k.yield_below_speed_mps;
  // Once begun, a yield goes on while the mover would still reach the robot
  // standing where it is (within the horizon; the robot is no longer slow by
  // then), for at most the horizon + yield_ttc_s.
  const bool going_on = yielding_ && std::isfinite(ttc_at_rest) && threat_.id == yield_id_ &&
                        p.time_s - yield_started_s_ <= k.tracker.horizon_s + k.yield_ttc_s;
  const double speed = threat_.velocity.norm();
  if (!(due || going_on) || p.scan == nullptr || !(speed > 0.0)) {
    yielding_ = false;
    yield_turn_sign_ = 0;
    return std::nullopt;
  }
  if (!yielding_) {
    yielding_ = true;
    yield_id_ = threat_.id;
    yield_started_s_ = p.time_s;
    yield_turn_sign_ = 0;
  }
  // Across the mover's path, on the side of it the robot is on (the side
  // with more room when nearly on its line, or when that side is blocked).
  const Eigen::Vector2d u = threat_.velocity / speed, n(-u.y(), u.x());
  const double lateral = n.dot(Eigen::Vector2d(p.x_m - threat_.position.x(), p.y_m - threat_.position.y()));
  const auto robot_frame = [&](const Eigen::Vector2d& d) {
    return geometry::wrap_angle(std::atan2(d.y(), d.x()) - p.heading_rad);
  };
  FreeRunGeometry body;
  body.ring_radius_m = params_.footprint_radius_m;
  body.half_width_m = params_.footprint_radius_m + 0.05;
  body.join_m = 2.0 * body.half_width_m;
  constexpr double kLook = 1.0, kBlocked = 0.3, kNearLine = 0.05, kBrakeMps2 = 0.4, kStopMarginM = 0.05;
  const double a_pos = robot_frame(n), a_neg = robot_frame(-n);
  const double run_pos = free_run(*p.scan, body, a_pos, kLook),
               run_neg = free_run(*p.scan, body, a_neg, kLook);
  int side = lateral > kNearLine ? 1 : lateral < -kNearLine ? -1 : (run_pos >= run_neg ? 1 : -1);
  const double run_side = side > 0 ? run_pos : run_neg, run_other = side > 0 ? run_neg : run_pos;
  if (run_side < kBlocked && run_other > run_side) side = -side;
  const double a = side > 0 ? a_pos : a_neg;
  if (k.yield_reverse_mps > 0.0 && std::abs(a) > std::numbers::pi / 2) {
    // Back off: the robot's rear towards the way aside.
    Motion m;
    const double turn = geometry::wrap_angle(a - std::numbers::pi);
    const double behind = free_run(*p.scan, body, std::numbers::pi, kLook);
    const double v = std::min(k.yield_reverse_mps * std::max(0.0, std::cos(turn)),
                              std::sqrt(2.0 * kBrakeMps2 * std::max(0.0, behind - kStopMarginM)));
    m.delta_heading_rad = turn;
    m.delta_speed_mps = -v - p.speed_mps;
    return m;
  }
  return drive_towards(a, std::min(k.yield_speed_mps, p.max_speed_mps), p, body, kStopMarginM,
                       yield_turn_sign_);
}

void Navigator::update_approach(const RobotMotion& robot, double time_s) noexcept {
  const Threat fresh = tracker_->nearest_approaching(robot);
  if (fresh.found) {
    approach_ = fresh;
    approach_id_ = fresh.id;
    approach_position_ = fresh.position;
    approach_velocity_ = fresh.velocity;
    approach_seen_s_ = time_s;
    return;
  }
  // Missed for a scan or two (between beams, its velocity forgotten by the
  // tracker meanwhile): carried on where it was going.
  const double age = time_s - approach_seen_s_;
  if (approach_id_ != 0 && age >= 0.0 && age <= params_.tracking.approach_hold_s) {
    approach_ = assess_point(robot, approach_position_ + approach_velocity_ * age, approach_velocity_,
                             params_.tracking.tracker.horizon_s);
    approach_.id = approach_id_;
    return;
  }
  approach_ = Threat{};
  approach_id_ = 0;
}

Navigator::Navigator(const NavigatorParams& params, const ControllerSet& controllers,
                     const BehaviorRegistry& registry)
    : params_(params),
      reducer_(params.scan_radius_m, geometry::deg2rad(params.velocity.obstacle_sector_deg)),
      progress_(params.stuck) {
  const BehaviorContext context{params_, controllers};
  seek_ = registry.create(params_.seek_behavior, context, "behaviors.seek");
  if (params_.escape.enabled) escape_ = registry.create(params_.escape.behavior, context, "behaviors.escape");
  if (params_.guard.enabled && params_.guard.memory_s > 0.0) guard_memory_.resize(kGuardMemory);
  if (params_.guard.enabled && params_.guard.measured_closing_min_mps > 0.0) {
    for (auto* v : {&beam_closing_, &last_closing_, &pending_closing_})
      v->reserve(params_.tracking.tracker.max_beams);
    last_points_.reserve(params_.tracking.tracker.max_beams);
  }
  if (params_.tracking.enabled) {
    TrackerParams t = params_.tracking.tracker;
    t.ring_radius_m = params_.footprint_radius_m;  // readings are clearances from the ring
    tracker_ = std::make_unique<Tracker>(t);
  }
}

std::string_view Navigator::active_behavior() const noexcept {
  return escaping_ && escape_ ? escape_->type() : seek_->type();
}

void Navigator::set_goal(const Goal& goal) {
  if (goal_ && goal_->id == goal.id && goal_->x_m == goal.x_m && goal_->y_m == goal.y_m) {
    goal_ = goal;  // limits may change without restarting the goal
    return;
  }
  clear_goal();
  goal_ = goal;
}

void Navigator::clear_goal() {
  if (escaping_ && escape_) escape_->deactivate();
  goal_.reset();
  goal_started_ = false;
  arrived_ = false;
  escaping_ = false;
}

double Navigator::brake(double speed_mps) const noexcept {
  if (!std::isfinite(speed_mps)) return 0.0;
  return -std::clamp(speed_mps, -params_.max_delta_speed_mps, params_.max_delta_speed_mps);
}

StepOutput Navigator::stop(double speed_mps) const noexcept {
  StepOutput out;
  out.delta_heading_rad = 0.0;
  // A stop asks for zero speed at once; the robot's own deceleration limit applies.
  out.delta_speed_mps = std::isfinite(speed_mps) ? -speed_mps : 0.0;
  out.state = NavState::kStopped;
  out.goal_id = goal_ ? goal_->id : 0;
  out.nearest_obstacle_m = std::numeric_limits<double>::infinity();
  return out;
}

void Navigator::remember_returns(const StepInput& in) noexcept {
  if (guard_memory_.empty()) return;
  const ScanView& scan = in.scan;
  const double ring = params_.footprint_radius_m, far = params_.guard.look_m + ring;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || ring + r > far) continue;
    const double a = scan.beam_angle_rad(i, in.heading_rad);
    guard_memory_[guard_next_] = {in.x_m + (ring + r) * std::cos(a), in.y_m + (ring + r) * std::sin(a),
                                  in.time_s};
    guard_next_ = (guard_next_ + 1) % guard_memory_.size();
  }
}

void Navigator::measure_closing(const StepInput& in) noexcept {
  const GuardParams& g = params_.guard;
  if (!g.enabled || !(g.measured_closing_min_mps > 0.0)) return;
  const ScanView& scan = in.scan;
  const std::size_t n = scan.ranges_m.size();
  beam_closing_.assign(n, 0.0F);
  pending_closing_.assign(n, 0.0F);
  if (last_closing_.size() != n) last_closing_.assign(n, 0.0F);
  const double dt = in.time_s - last_time_s_;
  const double ring = params_.footprint_radius_m;
  if (have_last_scan_ && last_points_.size() == n && dt > 0.0 && last_angle_increment_rad_ > 0.0) {
    // A point is compared only along the same direction in the world as a
    // beam of the last scan (within an eighth of the beams' spacing: a
    // turning ring's beams point elsewhere); a surface, from any direction
    // between two of the last scan's beams.
    const double tolerance = 0.125 * last_angle_increment_rad_;
    const Eigen::Vector2d centre(in.x_m, in.y_m);
    const auto wrap = [n](long long b) {
      const auto m = static_cast<long long>(n);
      return static_cast<std::size_t>((b % m + m) % m);
    };
    const auto last_point = [&](long long k, Eigen::Vector2d& q) {
      q = last_points_[wrap(k)];
      return std::isfinite(q.x());
    };
    const auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return a.x() * b.y() - a.y() * b.x();
    };
    for (std::size_t i = 0; i < n; ++i) {
      const double r = scan.ranges_m[i];
      if (!std::isfinite(r) || r > g.look_m) continue;
      const double a = scan.beam_angle_rad(i, in.heading_rad);
      const double k =
          geometry::wrap_angle(a - last_heading_rad_ - last_angle_min_rad_) / last_angle_increment_rad_;
      const auto j0 = static_cast<long long>(std::floor(k));
      const double f = k - static_cast<double>(j0);
      // Where this beam would meet what the last scan's beams hit, were it
      // at rest, taken as the nearest of the explanations: a point (an
      // isolated return, along the same direction: nearer by the robot's
      // displacement along the beam), or the surface through two
      // neighbouring returns of the last scan (a wall seen at a grazing
      // angle comes much nearer along a beam that has moved a few
      // centimetres sideways with the robot, and did not move). The
      // nearest: what a body at rest could explain is not taken for motion.
      // None (the beam between two returns that are not one surface, or
      // nothing seen there): not measured.
      const Eigen::Vector2d u(std::cos(a), std::sin(a));
      double at_rest = std::numeric_limits<double>::infinity();
      Eigen::Vector2d q, q2;
      if (f * last_angle_increment_rad_ <= tolerance && last_point(j0, q)) {
        at_rest = std::min(at_rest, (q - centre).dot(u) - ring);
      }
      if ((1.0 - f) * last_angle_increment_rad_ <= tolerance && last_point(j0 + 1, q)) {
        at_rest = std::min(at_rest, (q - centre).dot(u) - ring);
      }
      for (long long s = j0 - 1; s <= j0 + 1; ++s) {
        if (!last_point(s, q) || !last_point(s + 1, q2)) continue;
        const Eigen::Vector2d e = q2 - q, w0 = q - centre;
        const double den = cross(u, e);
        if (std::abs(den) < 1e-12) continue;
        const double t = cross(w0, e) / den, along = cross(w0, u) / den;
        if (t > 0.0 && along >= 0.0 && along <= 1.0) at_rest = std::min(at_rest, t - ring);
      }
      if (!std::isfinite(at_rest)) continue;
      const double closing = (at_rest - r) / dt;
      if (!(closing > g.measured_closing_min_mps) || closing > g.measured_closing_max_mps) continue;
      // Only a closing that the last scan measured too, along its beams on
      // either side of this direction: a walker closes scan after scan,
      // while an edge or a slide over a surface that no explanation above
      // caught reads as a closing on one scan (measured in the doorway
      // rooms).
      bool before = false;
      for (long long s = j0 - 1; s <= j0 + 2; ++s) before = before || last_closing_[wrap(s)] > 0.0F;
      pending_closing_[i] = static_cast<float>(closing);
      if (before) beam_closing_[i] = static_cast<float>(closing);
    }
  }
  last_closing_.swap(pending_closing_);
  // This scan's returns in the world, once: the next step compares up to
  // five of them with each of its beams.
  last_points_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    const double rb = scan.ranges_m[b];
    const double ab = scan.beam_angle_rad(b, in.heading_rad);
    last_points_[b] = std::isfinite(rb) ? Eigen::Vector2d(in.x_m + (ring + rb) * std::cos(ab),
                                                          in.y_m + (ring + rb) * std::sin(ab))
                                        : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  last_heading_rad_ = in.heading_rad;
  last_time_s_ = in.time_s;
  last_angle_min_rad_ = scan.angle_min_rad;
  last_angle_increment_rad_ = scan.angle_increment_rad;
  have_last_scan_ = true;
}

double Navigator::remembered_free_run(double x_m, double y_m, double direction_rad,
                                      double now_s) const noexcept {
  const GuardParams& g = params_.guard;
  const double reach = params_.footprint_radius_m + g.margin_m;
  const double ux = std::cos(direction_rad), uy = std::sin(direction_rad);
  double best = g.look_m;
  // Newest first: the ring is written in time order, so the first entry
  // older than memory_s ends the walk (a step reads the last second's
  // returns, a few hundred, not the whole ring; never-written slots are
  // infinitely old).
  const std::size_t n = guard_memory_.size();
  for (std::size_t k = 1; k <= n; ++k) {
    const SeenReturn& q = guard_memory_[(guard_next_ + n - k) % n];
    if (now_s - q.t_s > g.memory_s) break;
    const double dx = q.x_m - x_m, dy = q.y_m - y_m;
    const double along = dx * ux + dy * uy;
    if (along <= 0.0) continue;  // behind the centre: moving away from it is free
    const double across = -dx * uy + dy * ux;
    if (std::abs(across) >= reach) continue;
    best = std::min(best, std::max(0.0, along - std::sqrt(reach * reach - across * across)));
  }
  return best;
}

StepOutput Navigator::finish(StepOutput out, const Motion& m, const Perception& p,
                             double min_speed) const noexcept {
  const double speed = p.speed_mps, max_speed = p.max_speed_mps;
  const double dh = std::isfinite(m.delta_heading_rad) ? m.delta_heading_rad : 0.0;
  out.delta_heading_rad = std::clamp(dh, -params_.max_delta_heading_rad, params_.max_delta_heading_rad);
  if (!std::isfinite(m.delta_speed_mps)) {
    out.delta_speed_mps = brake(speed);
    return out;
  }
  // Keep the speed in [0, max_speed] (no backing up: the scan ring is the
  // only sensor and the controllers reason about the direction of travel);
  // the one exception is a yield's back-off (min_speed < 0,
  // tracking.yield_reverse_mps).
  double dv =
      std::clamp(m.delta_speed_mps, min_speed - speed, std::max(max_speed - speed, min_speed - speed));
  // The guard (Nav2's collision monitor, "approach" mode): whatever the
  // behaviour asked, never faster than stopping short of what the ring sees
  // along the new direction of travel allows.
  const GuardParams& g = params_.guard;
  // No turn toward what closes on the robot from near by (a tracked mover,
  // a return closing by itself) while moving: the behaviour's turn is
  // withheld when it would bring the direction of travel nearer to it.
  // Braking is all the guard does otherwise, and a turn toward a walker at
  // the side makes the robot the one that closes.
  if (g.enabled && g.closing_turn_m > 0.0 && speed > 0.0 && out.delta_heading_rad != 0.0 &&
      p.scan != nullptr) {
    const auto turns_toward = [&](double bearing) {
      const double after = geometry::wrap_angle(bearing - out.delta_heading_rad);
      return std::abs(after) < std::abs(bearing) && std::abs(after) < 0.5 * std::numbers::pi;
    };
    bool withhold = false;
    if (tracker_ && threat_.moving && threat_.distance_m <= g.closing_turn_m) {
      withhold = turns_toward(geometry::wrap_angle(
          std::atan2(threat_.position.y() - p.y_m, threat_.position.x() - p.x_m) - p.heading_rad));
    }
    for (std::size_t i = 0; !withhold && i < beam_closing_.size() && i < p.scan->ranges_m.size(); ++i) {
      if (beam_closing_[i] > 0.0F && p.scan->ranges_m[i] <= g.closing_turn_m) {
        withhold = turns_toward(p.scan->beam_angle_rad(i));
      }
    }
    if (withhold) {
      out.delta_heading_rad = 0.0;
      out.guarded = true;
    }
  }
  if (g.enabled && p.scan != nullptr && speed + dv > 0.0) {
    const FreeRunGeometry body{params_.footprint_radius_m, params_.footprint_radius_m + g.margin_m, g.join_m};
    double ahead = free_run(*p.scan, body, out.delta_heading_rad, g.look_m);
    if (!guard_memory_.empty()) {
      ahead =
          std::min(ahead, remembered_free_run(p.x_m, p.y_m, p.heading_rad + out.delta_heading_rad, p.time_s));
    }
    // Stopped before what is ahead is met, which may itself close at w =
    // guard.ahead_closing_mps (a walker that does not see the robot): with c
    // the speed and a the deceleration, c^2 / 2a + w c / a <= gap. w = 0 is
    // a body at rest, c <= sqrt(2 a gap).
    const double closing = g.ahead_closing_mps, run = std::max(0.0, ahead - g.stop_margin_m);
    const double cap = std::sqrt(closing * closing + 2.0 * g.brake_mps2 * run) - closing;
    // What the ring cannot have seen yet (guard.unseen_clearance_m): a
    // body between its beams shows only once it is that near, and the
    // speed must be one that stops within it.
    const double blind_cap = g.unseen_clearance_m > 0.0 ? std::sqrt(2.0 * g.brake_mps2 * g.unseen_clearance_m)
                                                        : std::numeric_limits<double>::infinity();
    const double limit = std::min(cap, blind_cap);
    if (speed + dv > limit) {
      dv = limit - speed;
      out.guarded = true;
    }
    // A tracked mover closes in by itself: the robot's own speed toward it
    // must be one it can shed before they meet. With c that speed, w the
    // mover's, g the gap and a the deceleration: c <= a g / (c + w), i.e.
    // c <= (sqrt(w^2 + 4 a g) - w) / 2. The approach cue's body counts the
    // same way, before its track is classified moving.
    // The robot's speed toward a body at cos_to of the direction of travel
    // capped at `bound`.
    const auto cap_toward = [&](double cos_to, double bound) {
      if ((speed + dv) * cos_to > bound) {
        dv = bound / cos_to - speed;
        out.guarded = true;
      }
    };
    const auto shed_before_meeting = [&](const Threat& th) {
      if (!th.found || !std::isfinite(th.distance_m) || !(speed + dv > 0.0)) return;
      const Eigen::Vector2d to(th.position.x() - p.x_m, th.position.y() - p.y_m);
      const double d = to.norm();
      const double travel = p.heading_rad + out.delta_heading_rad;
      const Eigen::Vector2d u(std::cos(travel), std::sin(travel));
      const double cos_to = d > 0.0 ? u.dot(to) / d : 0.0;
      if (!(cos_to > 0.0)) return;
      const double w = d > 0.0 ? std::max(0.0, -th.velocity.dot(to) / d) : 0.0;
      const double gap = std::max(0.0, th.distance_m - g.stop_margin_m);
      cap_toward(cos_to, 0.5 * (std::sqrt(w * w + 4.0 * g.brake_mps2 * gap) - w));
    };
    // A return closing by itself (guard.measured_closing_min_mps), wherever
    // it is: the robot's speed toward it, c = v cos(beta), is one it sheds
    // before they meet with the return coming at its measured w.
    for (std::size_t i = 0; i < beam_closing_.size() && i < p.scan->ranges_m.size(); ++i) {
      const double w = beam_closing_[i];
      if (!(w > 0.0)) continue;
      const double beta = p.scan->beam_angle_rad(i) - out.delta_heading_rad;
      const double cos_to = std::cos(beta);
      if (!(cos_to > 0.0) || !(speed + dv > 0.0)) continue;
      const double gap = std::max(0.0, static_cast<double>(p.scan->ranges_m[i]) - g.stop_margin_m);
      cap_toward(cos_to, std::sqrt(w * w + 2.0 * g.brake_mps2 * gap) - w);
    }
    if (tracker_ && threat_.moving) shed_before_meeting(threat_);
    if (tracker_ && approach_.found && !(threat_.found && threat_.id == approach_.id)) {
      shed_before_meeting(approach_);
    }
  }
  out.delta_speed_mps = std::clamp(dv, -params_.max_delta_speed_mps, params_.max_delta_speed_mps);
  return out;
}

StepOutput Navigator::step(const StepInput& in) noexcept {
  const bool finite_state = std::isfinite(in.x_m) && std::isfinite(in.y_m) && std::isfinite(in.heading_rad) &&
                            std::isfinite(in.speed_mps) && std::isfinite(in.time_s);
  if (!finite_state || check_scan(in.scan) != ScanProblem::kNone) {
    state_ = NavState::kStopped;
    return stop(finite_state ? in.speed_mps : 0.0);
  }
  const ScanReducer::Result near = reducer_.reduce(in.scan);
  remember_returns(in);
  measure_closing(in);
  if (tracker_) {
    tracker_->update(in.scan, in.x_m, in.y_m, in.heading_rad, in.time_s);
    RobotMotion robot;
    robot.x_m = in.x_m;
    robot.y_m = in.y_m;
    robot.vx_mps = in.speed_mps * std::cos(in.heading_rad);
    robot.vy_mps = in.speed_mps * std::sin(in.heading_rad);
    robot.radius_m = params_.footprint_radius_m;
    threat_ = tracker_->nearest_moving(robot);
    if (params_.tracking.approach_cue) update_approach(robot, in.time_s);
  }
  StepOutput out;
  out.nearest_obstacle_m = near.all.detected ? near.all.distance_m : std::numeric_limits<double>::infinity();
  out.obstacle_angle_rad = near.all.angle_rad;
  if (!goal_) {
    state_ = NavState::kIdle;
    out.state = state_;
    out.delta_speed_mps = brake(in.speed_mps);
    return out;
  }
  const Goal& g = *goal_;
  out.goal_id = g.id;

  Perception p;
  p.time_s = in.time_s;
  p.dt_s = in.dt_s > 0.0 ? in.dt_s : params_.default_dt_s;
  p.realtime = in.realtime;
  p.x_m = in.x_m;
  p.y_m = in.y_m;
  p.heading_rad = in.heading_rad;
  p.speed_mps = in.speed_mps;
  p.scan = &in.scan;
  p.nearest = near.all;
  p.nearest_front = near.front;
  p.goal_x_m = g.x_m;
  p.goal_y_m = g.y_m;
  const double dx = g.x_m - in.x_m, dy = g.y_m - in.y_m;
  p.goal_distance_m = std::hypot(dx, dy);
  p.theta_rad = goal_angle(in.heading_rad, std::atan2(dy, dx));
  p.max_speed_mps = g.max_speed_mps > 0.0 ? g.max_speed_mps : params_.default_max_speed_mps;
  const double tolerance = g.tolerance_m > 0.0 ? g.tolerance_m : params_.arrival_tolerance_m;
  out.distance_to_goal_m = p.goal_distance_m;
  out.theta_rad = p.theta_rad;
  if (tracker_) {
    p.tracks = tracker_->tracks();
    if (params_.tracking.predicted_distance) p.predicted_front_m = predicted_front(p);
  }

  seek_->observe(p);
  if (escape_) escape_->observe(p);
  if (!goal_started_) {
    progress_.reset(in.time_s, p.goal_distance_m);
    halted_since_s_ = in.time_s;
    seek_->activate(p);
    goal_started_ = true;
  }
  if (!arrived_ && p.goal_distance_m <= tolerance) {
    arrived_ = true;  // latched until the next goal
    if (escaping_) {
      escape_->deactivate();
      escaping_ = false;
    }
  }
  // Tracking: a mover on a collision course with a slow robot (one at its
  // goal included) is yielded to, whatever behaviour is in control.
  const std::optional<Motion> aside = tracker_ ? yield(p) : std::nullopt;
  const double min_speed = -params_.tracking.yield_reverse_mps;
  if (arrived_) {
    state_ = NavState::kArrived;
    out.state = state_;
    if (aside) {
      out.yielding = true;
      return finish(out, *aside, p, min_speed);
    }
    if (g.stop_at_goal) {
      out.delta_speed_mps = brake(in.speed_mps);
      return out;
    }
    return finish(out, seek_->compute(p), p);
  }

  if (aside) {
    out.state = state_ = escaping_ ? NavState::kEscaping : NavState::kMoving;
    out.yielding = true;
    return finish(out, *aside, p, min_speed);
  }

  bool gave_up = false;
  if (escaping_) {
    if (escape_->done(p)) {
      escape_->deactivate();
      escaping_ = false;
      progress_.reset(in.time_s, p.goal_distance_m);
      halted_since_s_ = in.time_s;
      seek_->activate(p);
    } else if (in.time_s - escape_started_s_ >= params_.escape.max_duration_s || escape_->failed(p)) {
      escape_->gave_up();
      escape_->deactivate();
      escaping_ = false;
      gave_up = true;
      progress_.reset(in.time_s, p.goal_distance_m);
      halted_since_s_ = in.time_s;
      seek_->activate(p);
    } else {
      state_ = NavState::kEscaping;
      out.state = state_;
      return finish(out, escape_->compute(p), p);
    }
  }

  bool stuck = progress_.update(in.time_s, p.goal_distance_m);
  // Halted short of the goal (the velocity rules brake to a stop next to
  // obstacles and nothing starts them again): stuck without waiting for the window.
  if (std::abs(in.speed_mps) >= params_.stuck.halted_speed_mps) {
    halted_since_s_ = in.time_s;
  } else if (params_.stuck.halted_s > 0.0 && in.time_s - halted_since_s_ >= params_.stuck.halted_s) {
    stuck = true;
  }
  if (stuck && escape_) {
    seek_->deactivate();
    escape_->activate(p);
    escaping_ = true;
    escape_started_s_ = in.time_s;
    state_ = NavState::kEscaping;
    out.state = state_;
    return finish(out, escape_->compute(p), p);
  }
  state_ = stuck || gave_up ? NavState::kStuck : NavState::kMoving;
  out.state = state_;
  return finish(out, seek_->compute(p), p);
}

}  // namespace fzm::navigator
