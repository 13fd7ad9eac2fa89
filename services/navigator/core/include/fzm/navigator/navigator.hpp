#pragma once
/// @file
/// One robot's local navigator: per step, the scan reduced to the nearest
/// obstacle, the goal reduced to (d_g, theta), the active behaviour's motion,
/// the navigator's limits, arrival, stuck detection and the escape switch.
/// No DDS: the node (src/dds) converts messages to these structs.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "fzm/navigator/behavior.hpp"
#include "fzm/navigator/controllers.hpp"
#include "fzm/navigator/params.hpp"
#include "fzm/navigator/progress.hpp"
#include "fzm/navigator/scan.hpp"
#include "fzm/navigator/tracker.hpp"

namespace fzm::navigator {

/// Mirrors fzm::msg::NavState (same order; the node converts).
enum class NavState { kIdle, kMoving, kArrived, kStuck, kEscaping, kStopped };
std::string_view to_string(NavState state) noexcept;

/// A step's inputs: robot state and scan of the same step.
struct StepInput {
  std::uint64_t step = 0;
  double time_s = 0.0;  ///< simulated time
  double dt_s = 0.0;    ///< step length; <= 0: the parameters' default_dt_s
  /// The inputs come from a live clock, not a lockstep one: work handed off
  /// the control path (escape.plan.background) is taken up once it is ready
  /// and never waited for. false (lockstep, simulations, tests): it is taken
  /// up exactly one step after it was asked for, waited for if need be, so
  /// that a run repeats.
  bool realtime = false;
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0, speed_mps = 0.0;
  ScanView scan;
};

struct Goal {
  std::uint32_t id = 0;
  double x_m = 0.0, y_m = 0.0;
  double tolerance_m = 0.0;    ///< <= 0: the navigator's arrival_tolerance_m
  double max_speed_mps = 0.0;  ///< <= 0: the navigator's default_max_speed_mps
  bool stop_at_goal = true;
};

struct StepOutput {
  double delta_heading_rad = 0.0;  ///< CCW positive, within max_delta_heading_rad
  double delta_speed_mps = 0.0;    ///< within max_delta_speed_mps; speed kept in [0, max speed]
  NavState state = NavState::kIdle;
  std::uint32_t goal_id = 0;
  double distance_to_goal_m = 0.0;  ///< 0 without a goal
  double nearest_obstacle_m = 0.0;  ///< +inf when nothing in the scan cylinder
  double theta_rad = 0.0;           ///< alpha - beta (diagnostics)
  double obstacle_angle_rad = 0.0;  ///< gamma (diagnostics)
  bool yielding = false;            ///< tracking: this step moves aside for a mover
  bool guarded = false;  ///< guard: this step's speed was capped to stop short of the ring's returns
};

/// Splits the ring once per geometry into the front sector the velocity
/// controller looks at; reduces a scan to both nearest obstacles in one pass.
class ScanReducer {
 public:
  ScanReducer(double radius_m, double front_sector_rad)
      : radius_(radius_m), half_front_(front_sector_rad / 2) {}
  struct Result {
    NearestObstacle all;    ///< whole cylinder
    NearestObstacle front;  ///< cylinder within the front sector
  };
  /// Allocation-free unless the ring's geometry changed since the last call.
  Result reduce(const ScanView& scan);

 private:
  void prepare(const ScanView& scan);
  double radius_, half_front_;
  double cached_min_ = 0.0, cached_inc_ = 0.0;
  std::size_t cached_n_ = 0;
  std::vector<double> angle_;         // wrapped beam angles
  std::vector<unsigned char> front_;  // beam inside the front sector
};

class Navigator {
 public:
  /// Builds the behaviours named by `params` from `registry`. Throws
  /// ParamError for unknown behaviour ids.
  Navigator(const NavigatorParams& params, const ControllerSet& controllers,
            const BehaviorRegistry& registry = default_registry());

  /// A new goal (or the same goal again: ignored when id and position match).
  void set_goal(const Goal& goal);
  /// Cancels the goal: the robot brakes, state idle.
  void clear_goal();
  const std::optional<Goal>& goal() const noexcept { return goal_; }

  /// One step. Never throws; allocation-free in the steady state.
  StepOutput step(const StepInput& in) noexcept;

  /// The command and status for a step whose inputs are unusable or late:
  /// zero speed asked at once (delta_v = -speed), no turn, state stopped.
  StepOutput stop(double speed_mps) const noexcept;

  NavState state() const noexcept { return state_; }
  const NavigatorParams& params() const noexcept { return params_; }
  std::string_view active_behavior() const noexcept;
  /// The tracker (tracking.enabled), or nullptr.
  const Tracker* tracker() const noexcept { return tracker_.get(); }
  /// Tracking: the nearest mover of the last step (found false when none).
  const Threat& last_threat() const noexcept { return threat_; }
  /// Tracking, approach cue: the body closing on the robot that the guard
  /// counted in the last step (found false when none).
  const Threat& last_approach() const noexcept { return approach_; }
  /// guard.measured_closing_min_mps: each beam's closing speed of the last
  /// step beyond what the robot's own motion explains (0 where none was
  /// measured or it is below the threshold); empty when off.
  std::span<const float> beam_closing() const noexcept {
    return {beam_closing_.data(), beam_closing_.size()};
  }

 private:
  double brake(double speed_mps) const noexcept;
  StepOutput finish(StepOutput out, const Motion& m, const Perception& p,
                    double min_speed = 0.0) const noexcept;
  /// Tracking: the move aside from threat_ when it is due (else nullopt).
  std::optional<Motion> yield(const Perception& p) noexcept;
  /// Tracking: the nearest mover's predicted clearance for the velocity
  /// controller (Perception::predicted_front_m).
  double predicted_front(const Perception& p) const noexcept;

  const NavigatorParams params_;
  ScanReducer reducer_;
  std::unique_ptr<Behavior> seek_;
  std::unique_ptr<Behavior> escape_;  // null when the switch is off
  std::unique_ptr<Tracker> tracker_;  // null when tracking is off
  Threat threat_;
  // The approach cue: the threat the guard counts, and the track it came
  // from when last seen closing (held tracking.approach_hold_s).
  Threat approach_;
  Eigen::Vector2d approach_position_ = Eigen::Vector2d::Zero(), approach_velocity_ = Eigen::Vector2d::Zero();
  std::uint32_t approach_id_ = 0;
  double approach_seen_s_ = -1e300;
  void update_approach(const RobotMotion& robot, double time_s) noexcept;
  int yield_turn_sign_ = 0;
  bool yielding_ = false;
  std::uint32_t yield_id_ = 0;
  double yield_started_s_ = 0.0;
  // The guard's memory of the ring's returns (world frame, when seen): a
  // thin body that falls between two beams of this step was on one of the
  // last steps'. A fixed ring, so that the step does not allocate.
  struct SeenReturn {
    double x_m = 0.0, y_m = 0.0, t_s = -1e300;
  };
  static constexpr std::size_t kGuardMemory = 4096;
  std::vector<SeenReturn> guard_memory_;
  std::size_t guard_next_ = 0;
  void remember_returns(const StepInput& in) noexcept;
  /// How far the footprint grown by guard.margin_m travels along
  /// `direction_rad` (world) from (x, y) before it touches a remembered
  /// return (capped at guard.look_m).
  double remembered_free_run(double x_m, double y_m, double direction_rad, double now_s) const noexcept;
  // guard.measured_closing_min_mps: the last scan (its returns in the
  // world, its heading and beam geometry) and each beam's measured closing
  // speed this step (0 where nothing closes by itself or it could not be
  // measured). Reserved for tracking.tracker.max_beams beams: the step does
  // not allocate.
  std::vector<Eigen::Vector2d> last_points_;  // the last scan's returns, world frame (NaN: none)
  std::vector<float> beam_closing_;
  // Each of the last scan's beams' closing before the persistence check,
  // and this scan's (swapped in at its end).
  std::vector<float> last_closing_, pending_closing_;
  double last_heading_rad_ = 0.0, last_time_s_ = 0.0;
  double last_angle_min_rad_ = 0.0, last_angle_increment_rad_ = 0.0;
  bool have_last_scan_ = false;
  /// Each beam's closing speed beyond the robot's own motion (beam_closing_),
  /// then this scan kept as the last one.
  void measure_closing(const StepInput& in) noexcept;
  ProgressMonitor progress_;
  std::optional<Goal> goal_;
  bool goal_started_ = false;  // progress monitor reset for this goal
  bool arrived_ = false;       // latched per goal
  bool escaping_ = false;
  double escape_started_s_ = 0.0;
  double halted_since_s_ = 0.0;  // last time the robot moved (stuck.halted_s)
  NavState state_ = NavState::kIdle;
};

}  // namespace fzm::navigator
