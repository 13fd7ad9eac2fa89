#include "fzm/sim/robots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace fzm::sim {

namespace {
bool valid_validity(double v) {
  return std::isfinite(v) && v > 0.0 && v <= kMaxCommandValidity_s;
}
double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}
}  // namespace

const char* to_string(SafetyKind kind) {
  switch (kind) {
    case SafetyKind::kCommandTimeout:
      return "command_timeout";
    case SafetyKind::kAtRest:
      return "at_rest";
    case SafetyKind::kResumed:
      return "resumed";
  }
  return "?";
}

bool CommandWatch::update(double now_s, double speed, double distance_m) {
  if (fresh_) {
    fresh_ = false;
    expire_reason_.clear();
    if (timed_out_) {
      timed_out_ = false;
      transitions_.push_back({SafetyKind::kResumed, speed, distance_m, 0.0, "command received"});
    }
    return false;
  }
  if (timed_out_ || !commanded_) return timed_out_;
  // 1e-9: ages are differences of whole steps; one that equals the timeout counts.
  const double age = now_s - last_s_;
  std::string reason;
  if (!expire_reason_.empty()) {
    reason = std::exchange(expire_reason_, {});
  } else if (enabled_ && age >= timeout_s_ - 1e-9) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "no command for %.3f s", age);
    reason = buf;
  } else {
    return false;
  }
  timed_out_ = true;
  rest_reported_ = false;
  transitions_.push_back({SafetyKind::kCommandTimeout, speed, distance_m, age, std::move(reason)});
  return true;
}

void CommandWatch::settled(double now_s, double speed, double distance_m) {
  if (!timed_out_ || rest_reported_ || speed != 0.0) return;
  rest_reported_ = true;
  transitions_.push_back({SafetyKind::kAtRest, 0.0, distance_m, now_s - last_s_, "at rest"});
}

std::optional<std::string> check_drive(const RobotSpec& spec, const DriveInput& cmd) {
  if (!std::isfinite(cmd.delta_heading_rad) || !std::isfinite(cmd.delta_speed_mps)) return "not finite";
  if (std::abs(cmd.delta_heading_rad) > std::numbers::pi) return "delta_heading_rad outside [-pi, pi]";
  if (std::abs(cmd.delta_speed_mps) > spec.max_speed_mps - spec.min_speed_mps) {
    return "delta_speed_mps larger than the robot's whole speed range";
  }
  if (!valid_validity(cmd.valid_for_s)) return "valid_for_s outside (0, 60]";
  return std::nullopt;
}

std::optional<std::string> check_joint(const ArmSpec& spec, const JointInput& cmd) {
  if (cmd.motor_command.size() != spec.links_m.size()) return "motor_command needs one value per joint";
  for (double t : cmd.motor_command) {
    if (!std::isfinite(t)) return "not finite";
    if (std::abs(t) > 1.0) return "motor_command outside [-1, 1]";
  }
  if (!valid_validity(cmd.valid_for_s)) return "valid_for_s outside (0, 60]";
  return std::nullopt;
}

MobileRobot::MobileRobot(const RobotSpec& spec)
    : spec_(spec), pose_(spec.start), speed_(spec.start_speed_mps), watch_(spec.command_timeout_s) {
  pose_.theta = geometry::wrap_angle(pose_.theta);
}

bool MobileRobot::command(const DriveInput& cmd, double now_s) {
  if (check_drive(spec_, cmd)) {
    ++refused_;
    return false;
  }
  pending_ = cmd;
  valid_until_s_ = now_s + cmd.valid_for_s;
  watch_.received(now_s);
  return true;
}

void MobileRobot::steer_omni(const DriveInput& cmd, double max_dv) {
  // The commanded velocity: the new speed along the new direction of travel.
  const double wanted_heading = pose_.theta + cmd.delta_heading_rad;
  const double wanted_speed =
      std::clamp(speed_ + cmd.delta_speed_mps, spec_.min_speed_mps, spec_.max_speed_mps);
  const Vec2 wanted{wanted_speed * std::cos(wanted_heading), wanted_speed * std::sin(wanted_heading)};
  const Vec2 now{speed_ * std::cos(pose_.theta), speed_ * std::sin(pose_.theta)};
  // The reachable velocity nearest to it: the change of the vector is
  // clamped to the disc of radius max_accel * dt (the drive's force limit),
  // so a larger steering grade turns further and/or sheds more speed.
  Vec2 change = wanted - now;
  const double size = norm(change);
  if (size > max_dv) change = change * (max_dv / size);
  const Vec2 v = now + change;
  const double s = norm(v);
  if (s < kOmniRestSpeed_mps) {
    // At rest the platform can set off in any direction: the direction of
    // travel takes the command whole.
    speed_ = 0.0;
    pose_.theta = geometry::wrap_angle(wanted_heading);
    return;
  }
  // The direction of travel is the velocity's, speed >= 0; a robot that
  // may back up (min_speed < 0) reads it backwards, speed < 0, when that is
  // nearer the commanded direction and within its backing speed.
  bool backwards = spec_.min_speed_mps < 0.0 && -s >= spec_.min_speed_mps &&
                   v.x * std::cos(wanted_heading) + v.y * std::sin(wanted_heading) < 0.0;
  if (s > spec_.max_speed_mps && -s >= spec_.min_speed_mps) backwards = true;
  pose_.theta = backwards ? std::atan2(-v.y, -v.x) : std::atan2(v.y, v.x);
  speed_ = std::clamp(backwards ? -s : s, spec_.min_speed_mps, spec_.max_speed_mps);
}

void MobileRobot::integrate(double now_s, double dt_s) {
  const double max_turn = spec_.max_turn_rate_radps * dt_s;
  const double max_dv = spec_.max_accel_mps2 * dt_s;
  const bool timed_out = watch_.update(now_s, speed_, path_length_ - path_at_command_);
  auto brake = [&](double dv) {
    speed_ = speed_ > 0.0 ? std::max(0.0, speed_ - dv) : std::min(0.0, speed_ + dv);
  };
  if (pending_) {
    if (spec_.kinematics == Kinematics::kOmni) {
      steer_omni(*pending_, max_dv);
    } else {
      pose_.theta =
          geometry::wrap_angle(pose_.theta + std::clamp(pending_->delta_heading_rad, -max_turn, max_turn));
      speed_ = std::clamp(speed_ + std::clamp(pending_->delta_speed_mps, -max_dv, max_dv),
                          spec_.min_speed_mps, spec_.max_speed_mps);
    }
    pending_.reset();
    path_at_command_ = path_length_;
  } else if (timed_out) {
    // The safe stop: the command timeout caps the hold (whatever valid_for_s said).
    brake(spec_.emergency_decel_mps2 * dt_s);
  } else if (now_s >= valid_until_s_) {
    brake(max_dv);
  }
  const Vec2 step{speed_ * std::cos(pose_.theta) * dt_s, speed_ * std::sin(pose_.theta) * dt_s};
  pose_.x += step.x;
  pose_.y += step.y;
  path_length_ += norm(step);
  watch_.settled(now_s + dt_s, speed_, path_length_ - path_at_command_);
}

Arm::Arm(const ArmSpec& spec)
    : spec_(spec),
      q_(spec.start_rad),
      qd_(spec.links_m.size(), 0.0),
      tau_(spec.links_m.size(), 0.0),
      watch_(spec.command_timeout_s) {}

bool Arm::command(const JointInput& cmd, double now_s) {
  if (check_joint(spec_, cmd)) {
    ++refused_;
    return false;
  }
  tau_ = cmd.motor_command;
  valid_until_s_ = now_s + cmd.valid_for_s;
  watch_.received(now_s);
  return true;
}

void Arm::integrate(double now_s, double dt_s) {
  const bool timed_out = watch_.update(now_s, max_abs(qd_), 0.0);
  if (timed_out || now_s >= valid_until_s_) std::fill(tau_.begin(), tau_.end(), 0.0);
  const double T = spec_.motor_time_constant_s;
  const double blend = T > 0.0 ? 1.0 - std::exp(-dt_s / T) : 1.0;
  const double max_dw = spec_.emergency_decel_radps2 * dt_s;
  for (std::size_t j = 0; j < q_.size(); ++j) {
    const double before = qd_[j];
    qd_[j] += (tau_[j] * spec_.max_joint_speed_radps[j] - qd_[j]) * blend;
    if (timed_out) {
      // The motor's own decay or the brake, whichever is stronger; never
      // past 0, and exactly 0 once slow (an exponential never gets there).
      const double braked = std::max(0.0, std::abs(before) - max_dw);
      qd_[j] = std::copysign(std::min(std::abs(qd_[j]), braked), before);
      if (std::abs(qd_[j]) < kJointRestThreshold_radps) qd_[j] = 0.0;
    }
    q_[j] += qd_[j] * dt_s;
    if (q_[j] <= spec_.joint_min_rad[j]) {
      q_[j] = spec_.joint_min_rad[j];
      qd_[j] = std::max(qd_[j], 0.0);
    } else if (q_[j] >= spec_.joint_max_rad[j]) {
      q_[j] = spec_.joint_max_rad[j];
      qd_[j] = std::min(qd_[j], 0.0);
    }
  }
  watch_.settled(now_s + dt_s, max_abs(qd_), 0.0);
}

std::vector<Vec2> Arm::joint_points() const {
  std::vector<Vec2> pts{spec_.base.position()};
  double angle = spec_.base.theta;
  for (std::size_t j = 0; j < q_.size(); ++j) {
    angle += q_[j];
    pts.push_back(pts.back() + Vec2{std::cos(angle), std::sin(angle)} * spec_.links_m[j]);
  }
  return pts;
}

}  // namespace fzm::sim
