#pragma once
// The geometric level's execution (chapter §4.3, Fig. 6): one robot's plan,
// step by step. Inside the step's sector, on its local metric map, the
// potential-field planner turns the step's target into sub-goals; they go to
// the reactive level as LocalGoals in the odometry (world) frame; the robot's
// pose and the navigator's status say when a sub-goal, a step and the plan
// are done; a door found closed, or the navigator stuck in front of one,
// makes the step BLOCKED so the topological level replans around it. A robot
// found wholly inside a sector its plan does not take it through (carried
// through a side door by a turn, or through a door closing on it) makes the
// step BLOCKED without a gateway: the topological level replans from there.
// A tracked obstacle that stands in the next door long enough (on_tracks)
// makes the step BLOCKED by an obstacle: the topological level routes
// around the door if it can, and if it sends the route through that door
// again (no other way) the robot waits before it until it is clear
// (docs/planner.md, "Blocked").
//
// Frames (docs/planner.md, "Frames"): the start sector's frame is placed in
// the odometry frame by its map `frame` (the robot's initial localisation);
// every further sector's frame is chained from the previous one through the
// gateway joining them (TopologicalMap::across), so only the start sector's
// `frame` is ever read.
//
// A pure state machine: inputs are method calls, outputs are returned values.
// No DDS, no clock, no threads.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "fzm/geometry/pose2.hpp"
#include "fzm/planner/map.hpp"
#include "fzm/planner/planner.hpp"
#include "fzm/planner/potential_field.hpp"

namespace fzm::planner {

struct ExecutionParams {
  double via_tolerance_m = 0.5;    ///< a via point (sub-goal, step end) counts as passed this close
  double final_tolerance_m = 0.4;  ///< the mission's goal counts as reached this close
  double max_speed_mps = 0.5;      ///< LocalGoal.max_speed_mps inside sectors
  double door_speed_mps = 0.3;     ///< ... on get-close-to and cross steps
  double blocked_radius_m = 3.0;   ///< the navigator stuck this close to the next door: that door is blocked
  int max_retries = 6;             ///< stuck elsewhere: skip a via point or re-plan, this often per step
  double door_tolerance_m = 0.2;   ///< get-close-to a door: this close (lined up before crossing)
  int door_retries = 1;  ///< stuck before a door: approach it again this often before it counts as blocked
  double opening_approach_m = 0.8;  ///< a step ending at an opening lines up this far in front of it
  /// A tracked obstacle standing in the next door this long (tracks' clock) blocks it; 0: never.
  double obstacle_dwell_s = 3.0;
  /// Waiting before such a door: held once a track has stood in it this long, gone on once
  /// none has for this long (the tracks' clock; a track's brief loss or a passing return is no change).
  double obstacle_clear_s = 1.0;
  double obstacle_speed_mps = 0.35;  ///< standing: not flagged moving, and slower than this
  double obstacle_depth_m = 0.6;     ///< in the door: within this of its line, before or behind it
  double obstacle_radius_m = 0.2;    ///< a track's body spans at least this about its position
  double passage_margin_m = 0.1;     ///< the robot needs 2 x its radius + this of the opening free
  PotentialFieldParams field;        ///< sub-goal planning inside a sector

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Mirrors fzm::msg::NavState (same order).
enum class NavFeedback { kIdle, kMoving, kArrived, kStuck, kEscaping, kStopped };

/// A confirmed track of the robot's navigator (fzm/nav/tracks), odometry frame.
struct TrackedObstacle {
  std::uint32_t id = 0;
  Vec2 position;
  Vec2 velocity;        ///< m/s
  bool moving = false;  ///< the tracker's flag: seen to move, and not slowed down since
  double size_m = 0.0;  ///< the widest its clusters have been
};

/// A plan as the geometric level receives it (fzm/mission/plan). An empty
/// step list means "stop": the mission was cancelled or has failed.
struct ExecPlan {
  std::uint32_t request_id = 0;
  std::uint32_t revision = 0;
  std::vector<PlanStep> steps;
  std::uint64_t epoch = 0;  ///< the topological instance that made it (docs/planner.md, "Epochs")
};

/// fzm/nav/local_goal, odometry frame.
struct LocalGoalCommand {
  std::uint32_t goal_id = 0;
  Vec2 position;
  double tolerance_m = 0.0;
  double max_speed_mps = 0.0;
  bool stop_at_goal = false;
  bool active = true;  ///< false: cancel, the robot stops
};

/// What to publish after an input, in this order: goals first, then reports
/// (so a replan answering a report can never be overtaken by a stale goal).
struct ExecutionOutput {
  std::vector<LocalGoalCommand> goals;
  std::vector<StepReport> reports;
  bool empty() const { return goals.empty() && reports.empty(); }
};

class Executor {
 public:
  enum class Phase {
    kIdle,            ///< no plan
    kWaitingForPose,  ///< a plan, but no pose of the robot yet
    kExecuting,
    kWaitingForPlan,  ///< a step reported blocked: waiting for the replan
    kHolding,         ///< before a door an obstacle stands in, with no other route: waiting for it to clear
    kFinished,        ///< the last step is done
    kFailed,          ///< a step failed
  };

  /// Throws std::invalid_argument on bad parameters. Goal ids start at
  /// `first_goal_id` (a restarted geometric level starts past its old ones).
  explicit Executor(std::shared_ptr<const TopologicalMap> map, ExecutionParams params = {},
                    std::uint32_t first_goal_id = 1);

  /// A plan for this robot. A plan of an older epoch than the current one
  /// is ignored, of a newer one (a restarted topological level) taken; in
  /// one epoch older (request, revision) pairs are ignored. A new request
  /// restarts the frame chain at its first step's sector; a new revision of
  /// the same request (in any epoch) keeps it. With no chain yet (a new
  /// request, or this level restarted mid-plan) the plan starts at the
  /// first step whose sector holds the robot: `resumed_at()`.
  ExecutionOutput on_plan(const ExecPlan& plan);
  /// The robot's pose in the odometry frame (fzm/mobile/state), every step.
  ExecutionOutput on_pose(const Pose2& odom);
  /// The navigator's status (fzm/nav/status) for goal `goal_id`.
  ExecutionOutput on_nav_status(std::uint32_t goal_id, NavFeedback state);
  /// A gateway's state as observed (fzm/sim/world, a door sensor): a closed
  /// door on the rest of the route blocks the current step.
  ExecutionOutput on_gateway_state(std::string_view gateway, bool open);
  /// The robot's confirmed tracks at simulated time `time_s` (fzm/nav/tracks):
  /// each sample replaces the last. A track standing in the next door for
  /// `obstacle_dwell_s` blocks it by an obstacle (once per door and request);
  /// a door so reported that a later plan still takes is waited before
  /// (Phase::kHolding) while any standing track is in it.
  ExecutionOutput on_tracks(double time_s, const std::vector<TrackedObstacle>& tracks);

  Phase phase() const { return phase_; }
  std::size_t step_index() const { return step_; }
  /// The step the current plan was started at (0 unless resumed further on).
  std::size_t resumed_at() const { return resumed_at_; }
  /// The sector the robot is in (index into the map's sectors), once known.
  std::optional<std::size_t> current_sector() const { return sector_; }
  /// T_odom<-sector, for the sectors chained so far in this request.
  std::optional<Pose2> sector_frame(std::size_t sector) const;
  /// The remaining sub-goals of the current step, odometry frame (the first is the active goal).
  const std::vector<Vec2>& subgoals() const { return subgoals_; }
  /// The last goal sent.
  const std::optional<LocalGoalCommand>& active_goal() const { return goal_; }
  /// Doors reported blocked by an obstacle in this request.
  const std::set<std::string, std::less<>>& obstacle_doors() const { return obstacle_reported_; }

 private:
  void start(ExecutionOutput& out);
  std::size_t localise_in_plan();
  void enter_step(ExecutionOutput& out);
  void advance(ExecutionOutput& out);
  void send_current(ExecutionOutput& out);
  void cancel(ExecutionOutput& out);
  void report(ExecutionOutput& out, StepState state, std::string reason, std::string gateway = {});
  void block(ExecutionOutput& out, const std::string& gateway, std::string reason, bool stop = true);
  void fail(ExecutionOutput& out, std::string reason);
  void handle_stuck(ExecutionOutput& out);
  bool check_closed(ExecutionOutput& out);
  bool check_strayed(ExecutionOutput& out);
  bool running() const { return phase_ == Phase::kExecuting || phase_ == Phase::kHolding; }
  std::optional<Pose2> door_frame(std::size_t gateway) const;
  bool obstructs(std::size_t gateway, const TrackedObstacle& track) const;
  bool in_doorway(std::size_t gateway) const;
  bool obstructed(std::size_t gateway) const;
  bool check_obstacle(ExecutionOutput& out);
  void hold(ExecutionOutput& out, std::size_t gateway);
  void enter_sector(std::size_t sector);
  bool chain_to(std::size_t sector, std::string& error);
  bool chain(std::size_t from, std::size_t sector, std::size_t hint_step, std::string& error);
  std::optional<Vec2> target_of(std::size_t index);
  bool already_past();
  bool reached(Vec2 odom) const;
  std::vector<Vec2> plan_step_subgoals(std::string& note);
  std::optional<std::size_t> next_door() const;
  const LocalMap& local(std::size_t sector);
  bool last_step() const { return step_ + 1 == plan_.steps.size(); }
  std::string step_name() const;

  std::shared_ptr<const TopologicalMap> map_;
  ExecutionParams params_;
  std::map<std::size_t, LocalMap> local_maps_;

  ExecPlan plan_;
  bool have_plan_ = false;
  bool resume_ = false;  // no frame chain when the plan came: start where the robot is
  Phase phase_ = Phase::kIdle;
  std::size_t step_ = 0;
  std::size_t resumed_at_ = 0;
  int retries_ = 0;
  int door_tries_ = 0;
  std::optional<Pose2> pose_;            // odometry frame
  std::optional<std::size_t> sector_;    // the sector the robot is in
  std::optional<std::size_t> leaving_;   // the one it came from, until it is wholly inside sector_
  std::map<std::size_t, Pose2> frames_;  // T_odom<-sector
  std::vector<Vec2> subgoals_;           // odometry frame; front = active
  std::optional<LocalGoalCommand> goal_;
  std::uint32_t next_goal_id_ = 1;
  std::set<std::string, std::less<>> closed_;  // doors observed closed
  // Tracks standing in the next door: since when (tracks' clock), by track id.
  struct Standing {
    std::size_t gateway = 0;
    double since_s = 0.0;
    Vec2 position;
  };
  std::map<std::uint32_t, Standing> standing_;
  double tracks_time_s_ = 0.0;
  double obstructed_at_s_ = 0.0;                          // the held door was last seen obstructed then
  std::set<std::string, std::less<>> obstacle_reported_;  // this request's doors blocked by obstacles
  std::optional<std::size_t> holding_;                    // the door waited before (Phase::kHolding)
};

}  // namespace fzm::planner
