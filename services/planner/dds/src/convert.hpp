#pragma once
// Messages <-> the planner core's plain structs. The only place that knows both.

#include <optional>
#include <string>
#include <vector>

#include "fzm/dds/geometry_msg.hpp"
#include "fzm/msg/mission.h"
#include "fzm/msg/mobile.h"
#include "fzm/planner/execution.hpp"
#include "fzm/planner/map.hpp"
#include "fzm/planner/mission.hpp"

namespace fzm::planner::dds_edge {

using ::fzm::dds::from_msg;  // Pose2D, Point2D: fzm/dds/geometry_msg.hpp
using ::fzm::dds::to_msg;

msg::Plan to_msg(const std::string& robot, const PlanRelease& plan, const TopologicalMap& map);
/// nullopt (with `error` set) when a step names a sector the map lacks.
std::optional<ExecPlan> from_msg(const msg::Plan& plan, const TopologicalMap& map, std::string& error);

msg::StepStatus to_msg(const std::string& robot, const StepReport& report);
StepReport from_msg(const msg::StepStatus& status);

msg::MissionStatus to_msg(const MissionStatusReport& status);
MissionRequest from_msg(const msg::NavigationRequest& request);

msg::LocalGoal to_msg(const std::string& robot, const LocalGoalCommand& goal);
NavFeedback from_msg(msg::NavState state);
std::vector<TrackedObstacle> from_msg(const msg::TrackedObstacles& tracks);

msg::TopologicalMap to_msg(const TopologicalMap& map);

}  // namespace fzm::planner::dds_edge
