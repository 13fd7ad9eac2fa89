#pragma once
// `fzm goal ROBOT PLACE`: sends a navigation request and follows the
// mission's status until it ends, printing the plan and the progress.
// MissionFollower is the part without DDS (what to print, when it is over,
// the exit code); run_goal_command adds the topics.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "fzm/geometry/pose2.hpp"
#include "fzm/planner/mission.hpp"

namespace fzm::planner {

/// Exit codes of `fzm goal`.
enum GoalExit : int {
  kGoalArrived = 0,
  kGoalFailed = 1,
  kGoalUsage = 2,
  kGoalCancelled = 3,
  kGoalTimeout = 4,  ///< no planner answered, or the mission did not end in time
};

/// A plan as `fzm goal` shows it.
struct PlanSummary {
  std::uint32_t request_id = 0;
  std::uint32_t revision = 0;
  std::vector<std::string> steps;  ///< "cross D4"
  double total_cost_m = 0.0;
  std::vector<std::string> blocked;
  std::uint64_t epoch = 0;  ///< the topological instance (a restarted one counts revisions from 1 again)
};

class MissionFollower {
 public:
  MissionFollower(std::string robot, std::uint32_t request_id);

  /// Lines to print. Samples of other robots or requests are ignored.
  std::vector<std::string> on_plan(const std::string& robot, const PlanSummary& plan);
  std::vector<std::string> on_status(const MissionStatusReport& status);

  /// Set once the mission has ended.
  std::optional<int> exit_code() const { return exit_; }

 private:
  std::string robot_;
  std::uint32_t request_id_;
  std::uint64_t epoch_ = 0;
  std::uint32_t revision_ = 0;
  std::vector<std::string> steps_;
  std::optional<MissionStatusReport> last_;
  std::optional<int> exit_;
};

struct GoalCommandOptions {
  std::string robot;
  std::string place;                  ///< resolve_location syntax, or a sector with `pose`
  std::optional<Pose2> pose;          ///< in the sector's frame (--pose x,y[,deg])
  std::uint32_t request_id = 0;       ///< 0: one is made from the clock and the pid
  double timeout_s = 0.0;             ///< 0: wait for ever
  double discovery_timeout_s = 10.0;  ///< wait this long for a planner to match
  bool cancel = false;
  std::optional<int> domain;  ///< default: $FZM_DOMAIN, else 0
};

/// Returns a GoalExit code.
int run_goal_command(const GoalCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace fzm::planner
