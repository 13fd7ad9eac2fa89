#pragma once
/// @file
/// One arm under control, without DDS: its target, the fuzzy controller and
/// the motion monitor (idle, moving, arrived, stuck). The DDS node keeps one
/// session per arm id and calls step() once per simulator step.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fzm/arm/controller.hpp"
#include "fzm/arm/params.hpp"

namespace fzm::arm {

/// Mirrors fzm::msg::ArmMotionState.
enum class MotionState { kIdle, kMoving, kArrived, kStuck, kStopped };
const char* to_string(MotionState state) noexcept;

struct Target {
  std::uint32_t id = 0;
  std::vector<double> joints_rad;
  double tolerance_rad = 0.0;  ///< <= 0: the parameter file's arrival tolerance
};

/// Arrival and stuck detection on the distance to the target
/// (max_j |Δθ_j|), in simulated time.
class MotionMonitor {
 public:
  MotionMonitor(double stuck_time_s, double progress_rad);
  /// Forgets the progress history (new target).
  void reset();
  MotionState update(double time_s, double distance_rad, double tolerance_rad);

 private:
  double stuck_time_s_;
  double progress_rad_;
  std::optional<double> best_;  // smallest distance since the last progress
  double best_time_s_ = 0.0;
};

struct StepInput {
  std::uint64_t step = 0;
  std::int64_t stamp_ns = 0;  ///< simulated time
  std::span<const double> joints_rad;
  std::span<const LinkSense> links;
};

struct StepOutput {
  std::uint64_t step = 0;
  std::vector<double> tau;  ///< one per joint; zero unless moving towards a target
  MotionState state = MotionState::kIdle;
  double distance_rad = 0.0;  ///< max_j |θ_j − θ_j,target|; 0 without a target
  std::uint32_t target_id = 0;
  std::string error;  ///< why the step could not be computed (state kStopped), else empty
};

/// The units are shared by nobody: each session owns its controller (the
/// fuzzy controllers' scratch space is per object).
class ArmSession {
 public:
  ArmSession(const ArmParams& params, ArmController controller);

  std::size_t links() const noexcept { return controller_.links(); }
  const std::optional<Target>& target() const noexcept { return target_; }
  /// Sets a new target (a changed id, or changed joints, resets the monitor).
  /// Returns an error message when its size does not fit the arm.
  std::optional<std::string> set_target(Target target);
  /// The joint limits of the arm this session drives, from its description
  /// (fzm/sim/robot_description): from then on a target outside them is
  /// refused, since the arm could never arrive there. Returns an error
  /// message (and keeps no limits) when the description has another number
  /// of joints than this session has link controllers, or a bound is not
  /// finite or min > max.
  std::optional<std::string> set_joint_limits(std::vector<double> min_rad, std::vector<double> max_rad);

  /// One control step. The output's state is kStopped with zero motion and
  /// `error` set when the input does not fit the arm.
  StepOutput step(const StepInput& input);
  /// Zero motion, state kStopped: what the node publishes when inputs are late.
  StepOutput stopped(std::uint64_t step) const;

  /// Per-unit trace of the last step.
  std::span<const UnitTrace> trace() const noexcept { return trace_; }

 private:
  ArmParams params_;
  ArmController controller_;
  MotionMonitor monitor_;
  std::optional<Target> target_;
  std::vector<double> joint_min_rad_, joint_max_rad_;  // empty: not described
  std::vector<double> delta_;
  std::vector<UnitTrace> trace_;
  double last_distance_ = 0.0;
};

/// Loads the controllers named in `params` once; make_session() copies them
/// (cheap: compiled models are shared, scratch space is not).
class ArmFactory {
 public:
  explicit ArmFactory(ArmParams params);
  const ArmParams& params() const noexcept { return params_; }
  std::size_t links() const noexcept { return units_.size(); }
  ArmSession make_session() const;

 private:
  ArmParams params_;
  std::vector<LinkUnit> units_;
};

}  // namespace fzm::arm
