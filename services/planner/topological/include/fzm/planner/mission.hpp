#pragma once
// The topological level's side of a mission (chapter §4.3, Fig. 6): one
// robot's navigation request becomes a plan; the geometric level's step
// reports move the mission on; a blocked gateway is excluded and the route
// planned again from where the robot is; arrival, failure (with the reason)
// and cancellation end it. Status flows upward as MissionStatus.
//
// A pure state machine like the Executor (execution.hpp): no DDS, no clock.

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

/// Mirrors fzm::msg::MissionState (same order).
enum class MissionState { kIdle, kPlanning, kExecuting, kArrived, kFailed, kCancelled };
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
};

/// fzm/mission/plan as the topological level publishes it (an empty plan stops the geometric level).
struct PlanRelease {
  std::uint32_t request_id = 0;
  std::uint32_t revision = 0;
  Plan plan;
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

class Mission {
 public:
  /// `planner` outlives the mission.
  Mission(std::string robot_id, const TopologicalPlanner& planner, std::uint32_t max_replans = 10);

  /// A request for this robot. `odom` is its newest pose, if known; without
  /// one the mission waits in kPlanning for on_pose.
  MissionOutput on_request(const MissionRequest& request, const std::optional<Pose2>& odom);
  MissionOutput on_pose(const Pose2& odom);
  MissionOutput on_step(const StepReport& update);

  const MissionStatusReport& status() const { return status_; }
  const std::optional<PlanRelease>& plan() const { return plan_; }
  const std::vector<std::string>& blocked() const { return blocked_; }

 private:
  MissionOutput start_at(const Pose2& odom);
  MissionOutput plan_from(const Location& from, std::string why);
  MissionOutput finish(MissionState state, std::string reason, bool stop_executor);
  double done_cost(std::uint32_t steps_done) const;

  std::string robot_id_;
  const TopologicalPlanner& planner_;
  std::uint32_t max_replans_;
  std::optional<MissionRequest> request_;
  std::optional<Location> goal_;
  std::optional<PlanRelease> plan_;
  std::uint32_t revision_ = 0;
  std::vector<std::string> blocked_;
  bool waiting_for_pose_ = false;
  MissionStatusReport status_;
};

}  // namespace fzm::planner
