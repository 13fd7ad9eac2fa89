#include "fzm/arm/session.hpp"

#include <algorithm>
#include <cmath>

namespace fzm::arm {

const char* to_string(MotionState state) noexcept {
  switch (state) {
    case MotionState::kIdle:
      return "idle";
    case MotionState::kMoving:
      return "moving";
    case MotionState::kArrived:
      return "arrived";
    case MotionState::kStuck:
      return "stuck";
    case MotionState::kStopped:
      return "stopped";
  }
  return "?";
}

MotionMonitor::MotionMonitor(double stuck_time_s, double progress_rad)
    : stuck_time_s_(stuck_time_s), progress_rad_(progress_rad) {}

void MotionMonitor::reset() {
  best_.reset();
}

MotionState MotionMonitor::update(double time_s, double distance_rad, double tolerance_rad) {
  if (distance_rad <= tolerance_rad) {
    // Arrived; progress is counted afresh if the arm is pushed off again.
    best_.reset();
    return MotionState::kArrived;
  }
  if (!best_ || distance_rad <= *best_ - progress_rad_) {
    best_ = distance_rad;
    best_time_s_ = time_s;
    return MotionState::kMoving;
  }
  return time_s - best_time_s_ >= stuck_time_s_ ? MotionState::kStuck : MotionState::kMoving;
}

ArmSession::ArmSession(const ArmParams& params, ArmController controller)
    : params_(params),
      controller_(std::move(controller)),
      monitor_(params.stuck_time_s, params.stuck_progress_rad),
      delta_(controller_.links()),
      trace_(controller_.links()) {}

std::optional<std::string> ArmSession::set_target(Target target) {
  if (target.joints_rad.size() != links()) {
    return "target " + std::to_string(target.id) + " has " + std::to_string(target.joints_rad.size()) +
           " joints, the arm " + std::to_string(links());
  }
  for (const double q : target.joints_rad) {
    if (!std::isfinite(q)) return "target " + std::to_string(target.id) + " has a non-finite joint";
  }
  for (std::size_t j = 0; j < joint_min_rad_.size(); ++j) {
    const double q = target.joints_rad[j];
    if (q < joint_min_rad_[j] || q > joint_max_rad_[j]) {
      return "target " + std::to_string(target.id) + ": joint " + std::to_string(j + 1) + " at " +
             std::to_string(q) + " rad is outside the arm's limits [" + std::to_string(joint_min_rad_[j]) +
             ", " + std::to_string(joint_max_rad_[j]) + "] rad";
    }
  }
  const bool same = target_ && target_->id == target.id && target_->joints_rad == target.joints_rad;
  if (!same) monitor_.reset();
  target_ = std::move(target);
  return std::nullopt;
}

std::optional<std::string> ArmSession::set_joint_limits(std::vector<double> min_rad,
                                                        std::vector<double> max_rad) {
  if (min_rad.size() != links() || max_rad.size() != links()) {
    return "the arm is described with " + std::to_string(min_rad.size()) + " joints (" +
           std::to_string(max_rad.size()) + " upper limits); this fzm-arm has " + std::to_string(links()) +
           " link controllers";
  }
  for (std::size_t j = 0; j < links(); ++j) {
    if (!std::isfinite(min_rad[j]) || !std::isfinite(max_rad[j]) || min_rad[j] > max_rad[j])
      return "joint " + std::to_string(j + 1) + "'s described limits are not a finite interval";
  }
  joint_min_rad_ = std::move(min_rad);
  joint_max_rad_ = std::move(max_rad);
  return std::nullopt;
}

StepOutput ArmSession::stopped(std::uint64_t step) const {
  StepOutput out;
  out.step = step;
  out.tau.assign(links(), 0.0);
  out.state = MotionState::kStopped;
  out.distance_rad = target_ ? last_distance_ : 0.0;
  out.target_id = target_ ? target_->id : 0;
  return out;
}

StepOutput ArmSession::step(const StepInput& input) {
  StepOutput out = stopped(input.step);
  const std::size_t n = links();
  if (input.joints_rad.size() != n || input.links.size() != n) {
    out.error = "the arm reports " + std::to_string(input.joints_rad.size()) + " joints and " +
                std::to_string(input.links.size()) + " link scans; the controller has " + std::to_string(n) +
                " links";
    return out;
  }
  const bool finite = std::all_of(input.joints_rad.begin(), input.joints_rad.end(),
                                  [](double q) { return std::isfinite(q); }) &&
                      std::all_of(input.links.begin(), input.links.end(), [](const LinkSense& s) {
                        return std::isfinite(s.left_m) && std::isfinite(s.right_m);
                      });
  if (!finite) {
    out.error = "non-finite joint angle or distance";
    return out;
  }
  if (!target_) {
    out.state = MotionState::kIdle;
    return out;
  }
  double distance = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    // No wrapping: the joints have limits, and the short way round may
    // cross one. The chapter's Δθ_j = θ_j − θ_j,target.
    delta_[j] = input.joints_rad[j] - target_->joints_rad[j];
    distance = std::max(distance, std::abs(delta_[j]));
  }
  last_distance_ = distance;
  controller_.step(delta_, input.links, out.tau, trace_);
  const double tolerance =
      target_->tolerance_rad > 0.0 ? target_->tolerance_rad : params_.arrival_tolerance_rad;
  out.state = monitor_.update(static_cast<double>(input.stamp_ns) * 1e-9, distance, tolerance);
  out.distance_rad = distance;
  return out;
}

ArmFactory::ArmFactory(ArmParams params) : params_(std::move(params)) {
  validate(params_);
  try {
    units_ = load_units(params_.controllers);
    // Validates the set as a whole (indices, gain) once, here.
    ArmController check(units_, ControllerOptions{params_.propagation, params_.propagation_range_m,
                                                  params_.output_gain, params_.distal_rules});
  } catch (const std::exception& e) {
    // Load errors already name the controller file and line.
    throw ParamError(params_.source, 0, "controllers", e.what());
  }
}

ArmSession ArmFactory::make_session() const {
  return ArmSession(params_,
                    ArmController(units_, ControllerOptions{params_.propagation, params_.propagation_range_m,
                                                            params_.output_gain, params_.distal_rules}));
}

}  // namespace fzm::arm
