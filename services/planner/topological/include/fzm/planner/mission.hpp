#pragma once
// The topological level's side of a mission (chapter §4.3, Fig. 6): one
// robot's navigation request becomes a plan; the geometric level's step
// reports move the mission on; a blocked gateway is excluded and the route
// planned again from where the robot is; arrival, failure (with the reason)
// and cancellation end it. Status flows upward as MissionStatus.
//
// A pure state machine like the Executor (execution.hpp): no DDS, no clock.
//
// Restarts (docs/planner.md, "Restarts"): a mission belongs to one
// topological instance, its `epoch`; its plans carry it and it reads only the
// step reports that name it, so a restarted instance (a greater epoch) never
// takes an older instance's reports for its own. It ends `arrived` only when
// the robot's own pose (fzm/mobile/state) is within `arrival_tolerance_m` of
// the goal: a last step reported done elsewhere makes it plan again from
// where the robot is.
//
// A gateway blocked by an obstacle (StepReport::obstacle: a tracked body
// standing in a door, which may leave) is not a closed door: it is kept out
// of the mission's routes only while another route exists. A replan that
// finds none without it plans with every such gateway again (they are
// retried), and the geometric level waits before one still obstructed
// (docs/planner.md, "Blocked"): the mission does not fail for it.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/geometry/pose2.hpp"
#include "fzm/planner/map.hpp"
#include "fzm/planner/planner.hpp"

namespace fzm::planner {

/// fzm/mission/request.
struct MissionRequest {
  std::string robot_id;
  std::uint32_t request_id = 0;
  std::string goal_place;  ///< resolve_location syntax, or a sector id when has_pose
  bool has_pose = false;
  Pose2 pose;  ///< in goal_place's sector frame, when has_pose
  bool cancel = false;
};

/// Mirrors fzm::msg::MissionState (same order). kPaused: an input went
/// silent (the simulator); the mission resumes in the state it had.
enum class MissionState { kIdle, kPlanning, kExecuting, kArrived, kFailed, kCancelled, kPaused };
std::string_view to_string(MissionState state);

/// fzm/mission/status.
struct MissionStatusReport {
  std::string robot_id;
  std::uint32_t request_id = 0;
  MissionState state = MissionState::kIdle;
  std::uint32_t current_step = 0;
  std::uint32_t step_count = 0;
  double progress = 0.0;  ///< 0..1, by route cost done
  std::uint32_t replans = 0;
  std::string current_sector;
  std::string reason;
  std::uint64_t epoch = 0;  ///< the topological instance reporting
};

/// fzm/mission/plan as the topological level publishes it (an empty plan stops the geometric level).
struct PlanRelease {
  std::uint32_t request_id = 0;
  std::uint32_t revision = 0;
  Plan plan;
  std::uint64_t epoch = 0;  ///< the topological instance that made it
};

struct MissionOptions {
  std::uint32_t max_replans = 10;
  /// This topological instance (docs/planner.md, "Epochs"): in every plan
  /// and status; only step reports naming it count.
  std::uint64_t epoch = 0;
  /// The last step reported done counts as the arrival only with the
  /// robot's pose this close to the goal (fzm-sim checks 0.5 m).
  double arrival_tolerance_m = 0.5;
};

/// What to publish after an input: the plan first, then the status.
struct MissionOutput {
  std::optional<PlanRelease> plan;
  std::optional<MissionStatusReport> status;
};

/// Where the robot is, from its odometry pose: the sector whose `frame`
/// places the pose inside its outline (the robot's initial localisation,
/// docs/planner.md "Frames"); else the nearest sector within `slack_m`.
Result<Location> localise(const TopologicalMap& map, const Pose2& odom, double slack_m = 0.5);

/// A topological instance's epoch (docs/planner.md, "Epochs"). Under a
/// lockstep clock it is the step of the first clock the instance answers,
/// plus one: the same in every run of a scenario (1 when it starts with the
/// run), and greater for an instance restarted later in the run. Without one
/// (real time, or no clock yet) it is `wall_us`, the wall clock in
/// microseconds since 1970: greater for every later start, and unique.
std::uint64_t instance_epoch(std::optional<std::uint64_t> lockstep_step, std::uint64_t wall_us);

class Mission {
 public:
  /// `planner` outlives the mission.
  Mission(std::string robot_id, const TopologicalPlanner& planner, std::uint32_t max_replans = 10);
  Mission(std::string robot_id, const TopologicalPlanner& planner, MissionOptions options);

  /// A request for this robot. `odom` is its newest pose, if known; without
  /// one the mission waits in kPlanning for on_pose.
  MissionOutput on_request(const MissionRequest& request, const std::optional<Pose2>& odom);
  /// Every odometry pose of the robot (fzm/mobile/state): it starts a
  /// mission waiting for one, and the arrival check uses the newest.
  MissionOutput on_pose(const Pose2& odom);
  MissionOutput on_step(const StepReport& update);
  /// An input went silent (`reason` says which): a planning or executing
  /// mission is reported kPaused; inputs still move it on underneath.
  MissionOutput pause(const std::string& reason);
  /// The input is back: the state it had before pause().
  MissionOutput resume(const std::string& reason);
  bool paused() const { return paused_; }

  const MissionStatusReport& status() const { return status_; }
  const std::optional<PlanRelease>& plan() const { return plan_; }
  const std::vector<std::string>& blocked() const { return blocked_; }
  /// Gateways blocked by obstacles, avoided while another route exists.
  const std::vector<std::string>& obstacle_blocked() const { return obstacle_blocked_; }

 private:
  MissionOutput start_at(const Pose2& odom);
  MissionOutput plan_from(const Location& from, std::string why);
  MissionOutput finish(MissionState state, std::string reason, bool stop_executor);
  MissionOutput handle_request(const MissionRequest& request, const std::optional<Pose2>& odom);
  MissionOutput handle_step(const StepReport& update);
  MissionOutput arrive_or_replan();
  MissionOutput replan_from_pose(const std::string& why);
  template <class F>
  MissionOutput underneath(F&& handle);
  double done_cost(std::uint32_t steps_done) const;

  std::string robot_id_;
  const TopologicalPlanner& planner_;
  MissionOptions options_;
  std::optional<Pose2> odom_;     // the newest odometry pose
  bool arrival_pending_ = false;  // the last step is done; waiting for a pose to check it
  bool paused_ = false;
  MissionState resume_state_ = MissionState::kIdle;  // under kPaused
  std::string resume_reason_;
  std::string pause_reason_;
  std::optional<MissionRequest> request_;
  std::optional<Location> goal_;
  std::optional<PlanRelease> plan_;
  std::uint32_t revision_ = 0;
  std::vector<std::string> blocked_;           // closed doors, doors the navigator was stuck at
  std::vector<std::string> obstacle_blocked_;  // doors obstacles stood in
  bool waiting_for_pose_ = false;
  MissionStatusReport status_;
};

}  // namespace fzm::planner
