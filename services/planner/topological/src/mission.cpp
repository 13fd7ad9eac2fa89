#include "fzm/planner/mission.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <utility>

#include "fzm/geometry/polygon.hpp"

namespace fzm::planner {

std::string_view to_string(MissionState state) {
  switch (state) {
    case MissionState::kIdle:
      return "idle";
    case MissionState::kPlanning:
      return "planning";
    case MissionState::kExecuting:
      return "executing";
    case MissionState::kArrived:
      return "arrived";
    case MissionState::kFailed:
      return "failed";
    case MissionState::kCancelled:
      return "cancelled";
    case MissionState::kPaused:
      return "paused";
  }
  return "?";
}

Result<Location> localise(const TopologicalMap& map, const Pose2& odom, double slack_m) {
  std::optional<std::size_t> nearest;
  double nearest_d = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < map.sectors().size(); ++s) {
    const Sector& sector = map.sectors()[s];
    const Vec2 p = apply(inverse(sector.frame), odom.position());
    if (point_in_polygon(p, sector.outline))
      return Location{sector.id, s, compose(inverse(sector.frame), odom)};
    const double d = distance_to_boundary(sector.outline, p);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = s;
    }
  }
  if (nearest && nearest_d <= slack_m) {
    const Sector& sector = map.sectors()[*nearest];
    return Location{sector.id, *nearest, compose(inverse(sector.frame), odom)};
  }
  std::ostringstream msg;
  msg << "the robot's pose (" << odom.x << ", " << odom.y << ") lies in no sector of map '" << map.name()
      << "'";
  return PlanError{PlanError::Code::kUnknownLocation, msg.str()};
}

std::uint64_t instance_epoch(std::optional<std::uint64_t> lockstep_step, std::uint64_t wall_us) {
  if (lockstep_step) return *lockstep_step + 1;
  return std::max<std::uint64_t>(wall_us, 1);
}

Mission::Mission(std::string robot_id, const TopologicalPlanner& planner, std::uint32_t max_replans)
    : Mission(std::move(robot_id), planner, MissionOptions{max_replans}) {}

Mission::Mission(std::string robot_id, const TopologicalPlanner& planner, MissionOptions options)
    : robot_id_(std::move(robot_id)), planner_(planner), options_(options) {
  status_.robot_id = robot_id_;
  status_.epoch = options_.epoch;
}

namespace {
bool active(MissionState s) {
  return s == MissionState::kPlanning || s == MissionState::kExecuting;
}
}  // namespace

template <class F>
MissionOutput Mission::underneath(F&& handle) {
  if (!paused_) return handle();
  // The mission moves on under the pause (a report written before the
  // silence may still come); what is published stays kPaused while it lasts.
  paused_ = false;
  status_.state = resume_state_;
  status_.reason = resume_reason_;
  MissionOutput out = handle();
  if (active(status_.state)) {
    resume_state_ = status_.state;
    resume_reason_ = status_.reason;
    status_.state = MissionState::kPaused;
    status_.reason = pause_reason_;
    paused_ = true;
    if (out.status) out.status = status_;
  }
  return out;
}

MissionOutput Mission::pause(const std::string& reason) {
  if (paused_ || !active(status_.state)) return {};
  resume_state_ = status_.state;
  resume_reason_ = status_.reason;
  pause_reason_ = reason;
  status_.state = MissionState::kPaused;
  status_.reason = reason;
  paused_ = true;
  return {std::nullopt, status_};
}

MissionOutput Mission::resume(const std::string& reason) {
  if (!paused_) return {};
  paused_ = false;
  status_.state = resume_state_;
  status_.reason = resume_reason_.empty() ? reason : reason + "; " + resume_reason_;
  return {std::nullopt, status_};
}

MissionOutput Mission::on_request(const MissionRequest& request, const std::optional<Pose2>& odom) {
  if (request.robot_id != robot_id_) return {};
  if (odom) odom_ = *odom;
  return underneath([&] { return handle_request(request, odom); });
}

MissionOutput Mission::handle_request(const MissionRequest& request, const std::optional<Pose2>& odom) {
  if (request.cancel) {
    const bool active = status_.state == MissionState::kPlanning || status_.state == MissionState::kExecuting;
    if (!active) return {};
    waiting_for_pose_ = false;
    return finish(MissionState::kCancelled, "cancelled by request " + std::to_string(request.request_id),
                  true);
  }
  if (request_ && request_->request_id == request.request_id) return {};  // the same request again
  request_ = request;
  goal_.reset();
  blocked_.clear();
  obstacle_blocked_.clear();
  revision_ = 0;
  waiting_for_pose_ = false;
  arrival_pending_ = false;
  status_ = MissionStatusReport{};
  status_.robot_id = robot_id_;
  status_.epoch = options_.epoch;
  status_.request_id = request.request_id;
  status_.state = MissionState::kPlanning;
  const TopologicalMap& map = planner_.map();
  auto goal = request.has_pose ? pose_location(map, request.goal_place, request.pose)
                               : resolve_location(map, request.goal_place);
  if (!goal) return finish(MissionState::kFailed, goal.error().message, true);
  goal_ = goal.value();
  if (!odom) {
    waiting_for_pose_ = true;
    status_.reason = "waiting for the robot's pose";
    return {std::nullopt, status_};
  }
  return start_at(*odom);
}

MissionOutput Mission::on_pose(const Pose2& odom) {
  odom_ = odom;
  return underneath([&]() -> MissionOutput {
    if (arrival_pending_) return arrive_or_replan();
    if (!waiting_for_pose_) return {};
    waiting_for_pose_ = false;
    return start_at(odom);
  });
}

MissionOutput Mission::start_at(const Pose2& odom) {
  const auto here = localise(planner_.map(), odom);
  if (!here) return finish(MissionState::kFailed, here.error().message, true);
  Location from = here.value();
  from.id = robot_id_;
  return plan_from(from, "");
}

MissionOutput Mission::plan_from(const Location& from, std::string why) {
  std::vector<std::string> avoid = blocked_;
  avoid.insert(avoid.end(), obstacle_blocked_.begin(), obstacle_blocked_.end());
  auto plan = planner_.plan(from, *goal_, avoid);
  if (!plan && plan.error().code == PlanError::Code::kNoRoute && !obstacle_blocked_.empty()) {
    // Obstacles leave; closed doors do not. With no route around them, the
    // doors obstacles stood in are tried again: the geometric level waits
    // before one that is still obstructed.
    std::string doors;
    for (const std::string& g : obstacle_blocked_) doors += (doors.empty() ? "" : ", ") + g;
    obstacle_blocked_.clear();
    plan = planner_.plan(from, *goal_, blocked_);
    why += (why.empty() ? "" : "; ") + std::string("no route avoids ") + doors +
           ": through it again, waiting while the obstacle stands";
  }
  if (!plan) return finish(MissionState::kFailed, plan.error().message, true);
  ++revision_;
  arrival_pending_ = false;
  plan_ = PlanRelease{request_->request_id, revision_, std::move(plan.value()), options_.epoch};
  status_.state = MissionState::kExecuting;
  status_.current_step = 0;
  status_.step_count = static_cast<std::uint32_t>(plan_->plan.steps.size());
  status_.progress = 0.0;
  status_.current_sector = planner_.map().sectors()[from.sector].id;
  std::ostringstream reason;
  reason.setf(std::ios::fixed);
  reason.precision(1);
  if (!why.empty()) reason << why << "; ";
  reason << "plan revision " << revision_ << ": " << status_.step_count << " steps, "
         << plan_->plan.total_cost_m << " m";
  status_.reason = reason.str();
  return {plan_, status_};
}

MissionOutput Mission::finish(MissionState state, std::string reason, bool stop_executor) {
  MissionOutput out;
  arrival_pending_ = false;
  status_.state = state;
  status_.reason = std::move(reason);
  if (state == MissionState::kArrived) {
    status_.progress = 1.0;
    status_.current_step = status_.step_count;
  }
  if (stop_executor && request_) {
    // An empty plan stops the geometric level (the robot may be on its way).
    ++revision_;
    plan_ = PlanRelease{request_->request_id, revision_, Plan{}, options_.epoch};
    out.plan = plan_;
  }
  out.status = status_;
  return out;
}

double Mission::done_cost(std::uint32_t steps_done) const {
  const auto& steps = plan_->plan.steps;
  if (steps.empty()) return 0.0;
  const std::size_t n = std::min<std::size_t>(steps_done, steps.size());
  if (!(plan_->plan.total_cost_m > 0.0)) return static_cast<double>(n) / static_cast<double>(steps.size());
  double done = 0.0;
  for (std::size_t i = 0; i < n; ++i) done += steps[i].cost_m;
  return std::clamp(done / plan_->plan.total_cost_m, 0.0, 1.0);
}

MissionOutput Mission::arrive_or_replan() {
  // The geometric level says the last step is done; the robot's own pose
  // must agree (a report about another plan, or a level that lost its way,
  // must not end the mission `arrived` elsewhere).
  if (!odom_) {
    arrival_pending_ = true;
    status_.reason = "the last step is done: waiting for the robot's pose to confirm the arrival";
    return {std::nullopt, status_};
  }
  arrival_pending_ = false;
  const TopologicalMap& map = planner_.map();
  const Pose2 goal = compose(map.sectors()[goal_->sector].frame, goal_->pose);
  const double miss = distance(odom_->position(), goal.position());
  const std::string& place = plan_->plan.steps.back().object;
  if (miss <= options_.arrival_tolerance_m)
    return finish(MissionState::kArrived, "arrived at " + place, false);
  std::ostringstream why;
  why.setf(std::ios::fixed);
  why.precision(2);
  why << "the last step was reported done but the robot is " << miss << " m from " << place << " (tolerance "
      << options_.arrival_tolerance_m << " m)";
  return replan_from_pose(why.str());
}

MissionOutput Mission::replan_from_pose(const std::string& why) {
  if (status_.replans >= options_.max_replans)
    return finish(MissionState::kFailed,
                  "gave up after " + std::to_string(options_.max_replans) + " replans (last: " + why + ")",
                  true);
  const auto here = localise(planner_.map(), *odom_);
  if (!here) return finish(MissionState::kFailed, why + "; " + here.error().message, true);
  Location from = here.value();
  from.id = robot_id_;
  ++status_.replans;
  return plan_from(from, "replan " + std::to_string(status_.replans) + ": " + why);
}

MissionOutput Mission::on_step(const StepReport& u) {
  return underneath([&] { return handle_step(u); });
}

MissionOutput Mission::handle_step(const StepReport& u) {
  // Only reports about this instance's current plan count: (epoch, request,
  // revision). An older instance's reports (transient-local, still held by
  // the geometric level's writer) name another epoch.
  if (!plan_ || status_.state != MissionState::kExecuting || u.epoch != plan_->epoch ||
      u.request_id != plan_->request_id || u.revision != plan_->revision ||
      u.step_index >= plan_->plan.steps.size() || arrival_pending_)
    return {};  // stale, or for a mission that is over
  if (!u.sector.empty()) status_.current_sector = u.sector;
  switch (u.state) {
    case StepState::kActive:
      status_.current_step = u.step_index;
      status_.progress = done_cost(u.step_index);
      status_.reason = u.reason;
      return {std::nullopt, status_};
    case StepState::kDone:
      if (u.step_index + 1 == plan_->plan.steps.size()) return arrive_or_replan();
      status_.current_step = u.step_index + 1;
      status_.progress = done_cost(u.step_index + 1);
      status_.reason = "done: " + u.reason;
      return {std::nullopt, status_};
    case StepState::kFailed:
      return finish(MissionState::kFailed, "step " + std::to_string(u.step_index) + " failed: " + u.reason,
                    false);
    case StepState::kBlocked:
      break;
  }
  std::vector<std::string>& list = u.obstacle ? obstacle_blocked_ : blocked_;
  if (!u.blocked_gateway.empty() && std::find(list.begin(), list.end(), u.blocked_gateway) == list.end())
    list.push_back(u.blocked_gateway);
  if (status_.replans >= options_.max_replans)
    return finish(
        MissionState::kFailed,
        "gave up after " + std::to_string(options_.max_replans) + " replans (last: " + u.reason + ")", true);
  const auto sector = planner_.map().find_sector(u.sector);
  if (!sector)
    return finish(MissionState::kFailed, "step blocked in an unknown sector '" + u.sector + "': " + u.reason,
                  true);
  ++status_.replans;
  // The geometric level's pose may sit a little outside the outline (on an
  // opening's line); the route search does not need it inside.
  const Location from{robot_id_, *sector, u.pose};
  return plan_from(from, "replan " + std::to_string(status_.replans) + ": " + u.reason);
}

}  // namespace fzm::planner
