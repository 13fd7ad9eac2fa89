#include "convert.hpp"

namespace fzm::planner::dds_edge {

namespace {

msg::PlanAction to_msg(Action a) {
  switch (a) {
    case Action::kFollowCorridor:
      return msg::ACTION_FOLLOW_CORRIDOR;
    case Action::kTraverseJunction:
      return msg::ACTION_TRAVERSE_JUNCTION;
    case Action::kTraverseRoom:
      return msg::ACTION_TRAVERSE_ROOM;
    case Action::kGetCloseTo:
      return msg::ACTION_GET_CLOSE_TO;
    case Action::kCross:
      return msg::ACTION_CROSS;
  }
  return msg::ACTION_TRAVERSE_ROOM;
}

std::optional<Action> from_msg(msg::PlanAction a) {
  switch (a) {
    case msg::ACTION_FOLLOW_CORRIDOR:
      return Action::kFollowCorridor;
    case msg::ACTION_TRAVERSE_JUNCTION:
      return Action::kTraverseJunction;
    case msg::ACTION_TRAVERSE_ROOM:
      return Action::kTraverseRoom;
    case msg::ACTION_GET_CLOSE_TO:
      return Action::kGetCloseTo;
    case msg::ACTION_CROSS:
      return Action::kCross;
  }
  return std::nullopt;
}

msg::StepState to_msg(StepState s) {
  switch (s) {
    case StepState::kActive:
      return msg::STEP_ACTIVE;
    case StepState::kDone:
      return msg::STEP_DONE;
    case StepState::kBlocked:
      return msg::STEP_BLOCKED;
    case StepState::kFailed:
      return msg::STEP_FAILED;
  }
  return msg::STEP_FAILED;
}

StepState from_msg(msg::StepState s) {
  switch (s) {
    case msg::STEP_ACTIVE:
      return StepState::kActive;
    case msg::STEP_DONE:
      return StepState::kDone;
    case msg::STEP_BLOCKED:
      return StepState::kBlocked;
    case msg::STEP_FAILED:
      return StepState::kFailed;
  }
  return StepState::kFailed;
}

msg::MissionState to_msg(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return msg::MISSION_IDLE;
    case MissionState::kPlanning:
      return msg::MISSION_PLANNING;
    case MissionState::kExecuting:
      return msg::MISSION_EXECUTING;
    case MissionState::kArrived:
      return msg::MISSION_ARRIVED;
    case MissionState::kFailed:
      return msg::MISSION_FAILED;
    case MissionState::kCancelled:
      return msg::MISSION_CANCELLED;
    case MissionState::kPaused:
      return msg::MISSION_PAUSED;
  }
  return msg::MISSION_FAILED;
}

}  // namespace

msg::Plan to_msg(const std::string& robot, const PlanRelease& plan, const TopologicalMap& map) {
  msg::Plan m;
  m.robot_id(robot);
  m.epoch(plan.epoch);
  m.request_id(plan.request_id);
  m.revision(plan.revision);
  for (const PlanStep& s : plan.plan.steps) {
    msg::PlanStep step;
    step.action(to_msg(s.action));
    step.object_id(s.object);
    step.sector(map.sectors().at(s.sector).id);
    step.target(to_msg(s.target));
    step.cost_m(s.cost_m);
    m.steps().push_back(std::move(step));
  }
  m.total_cost_m(plan.plan.total_cost_m);
  m.blocked_gateways(plan.plan.blocked_gateways);
  return m;
}

std::optional<ExecPlan> from_msg(const msg::Plan& plan, const TopologicalMap& map, std::string& error) {
  ExecPlan out;
  out.epoch = plan.epoch();
  out.request_id = plan.request_id();
  out.revision = plan.revision();
  for (std::size_t i = 0; i < plan.steps().size(); ++i) {
    const msg::PlanStep& m = plan.steps()[i];
    const auto sector = map.find_sector(m.sector());
    const auto action = from_msg(m.action());
    if (!sector || !action) {
      error = "step " + std::to_string(i) + ": " +
              (!sector ? "no sector '" + m.sector() + "' in map '" + map.name() + "'"
                       : std::string("bad action"));
      return std::nullopt;
    }
    out.steps.push_back({*action, m.object_id(), *sector, from_msg(m.target()), m.cost_m()});
  }
  return out;
}

msg::StepStatus to_msg(const std::string& robot, const StepReport& r) {
  msg::StepStatus m;
  m.robot_id(robot);
  m.epoch(r.epoch);
  m.request_id(r.request_id);
  m.revision(r.revision);
  m.step_index(r.step_index);
  m.state(to_msg(r.state));
  m.blocked_gateway(r.blocked_gateway);
  // StepStatus has no field for "blocked by an obstacle": its reason says it (docs/planner.md, "Blocked").
  const std::string prefix = obstacle_reason_prefix(r.blocked_gateway);
  const bool marked = r.reason.compare(0, prefix.size(), prefix) == 0;
  m.reason(r.obstacle && !marked ? prefix + ": " + r.reason : r.reason);
  m.sector(r.sector);
  m.pose(to_msg(r.pose));
  return m;
}

StepReport from_msg(const msg::StepStatus& m) {
  StepReport r{m.request_id(),      m.revision(),        m.step_index(),
               from_msg(m.state()), m.blocked_gateway(), m.reason(),
               m.sector(),          from_msg(m.pose()),  m.epoch()};
  const std::string prefix = obstacle_reason_prefix(r.blocked_gateway);
  r.obstacle = r.state == StepState::kBlocked && !r.blocked_gateway.empty() &&
               r.reason.compare(0, prefix.size(), prefix) == 0;
  return r;
}

msg::MissionStatus to_msg(const MissionStatusReport& s) {
  msg::MissionStatus m;
  m.robot_id(s.robot_id);
  m.epoch(s.epoch);
  m.request_id(s.request_id);
  m.state(to_msg(s.state));
  m.current_step(s.current_step);
  m.step_count(s.step_count);
  m.progress(s.progress);
  m.replans(s.replans);
  m.current_sector(s.current_sector);
  m.reason(s.reason);
  return m;
}

MissionRequest from_msg(const msg::NavigationRequest& r) {
  return {r.robot_id().to_string(), r.request_id(), r.goal_place(), r.has_pose(),
          from_msg(r.pose()),       r.cancel()};
}

msg::LocalGoal to_msg(const std::string& robot, const LocalGoalCommand& g) {
  msg::LocalGoal m;
  m.robot_id(robot);
  m.goal_id(g.goal_id);
  m.position(to_msg(g.position));
  m.tolerance_m(g.tolerance_m);
  m.max_speed_mps(g.max_speed_mps);
  m.stop_at_goal(g.stop_at_goal);
  m.active(g.active);
  return m;
}

NavFeedback from_msg(msg::NavState s) {
  switch (s) {
    case msg::NAV_IDLE:
      return NavFeedback::kIdle;
    case msg::NAV_MOVING:
      return NavFeedback::kMoving;
    case msg::NAV_ARRIVED:
      return NavFeedback::kArrived;
    case msg::NAV_STUCK:
      return NavFeedback::kStuck;
    case msg::NAV_ESCAPING:
      return NavFeedback::kEscaping;
    case msg::NAV_STOPPED:
      return NavFeedback::kStopped;
  }
  return NavFeedback::kStopped;
}

msg::TopologicalMap to_msg(const TopologicalMap& map) {
  msg::TopologicalMap m;
  m.name(map.name());
  m.revision(1);
  for (const Sector& s : map.sectors()) {
    msg::MapSector ms;
    ms.id(s.id);
    ms.kind(s.kind == SectorKind::kRoom       ? msg::SECTOR_ROOM
            : s.kind == SectorKind::kCorridor ? msg::SECTOR_CORRIDOR
                                              : msg::SECTOR_JUNCTION);
    ms.frame(to_msg(s.frame));
    for (const Vec2& p : s.outline) ms.outline().push_back(to_msg(p));
    m.sectors().push_back(std::move(ms));
  }
  for (const Gateway& g : map.gateways()) {
    // A door onto two sectors (three sides) is published as one entry per
    // far side, both with its id: the message has two sides a gateway.
    for (std::size_t far = 1; far < g.sides.size(); ++far) {
      msg::MapGateway mg;
      mg.id(g.id);
      mg.kind(g.kind == GatewayKind::kDoor ? msg::GATEWAY_DOOR : msg::GATEWAY_OPENING);
      mg.sector_a(map.sectors()[g.sides[0].sector].id);
      mg.pose_a(to_msg(g.sides[0].pose));
      mg.sector_b(map.sectors()[g.sides[far].sector].id);
      mg.pose_b(to_msg(g.sides[far].pose));
      mg.width_m(g.width_m);
      mg.open(g.open);
      m.gateways().push_back(std::move(mg));
    }
  }
  for (const Place& p : map.places()) {
    msg::MapPlace mp;
    mp.id(p.id);
    mp.sector(map.sectors()[p.sector].id);
    mp.pose(to_msg(p.pose));
    m.places().push_back(std::move(mp));
  }
  return m;
}

std::vector<TrackedObstacle> from_msg(const msg::TrackedObstacles& m) {
  std::vector<TrackedObstacle> out;
  out.reserve(m.tracks().size());
  for (const msg::TrackedObstacle& t : m.tracks())
    out.push_back({t.id(), from_msg(t.position()), {t.vx_mps(), t.vy_mps()}, t.moving(), t.size_m()});
  return out;
}

}  // namespace fzm::planner::dds_edge
