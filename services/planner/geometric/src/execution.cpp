#include "fzm/planner/execution.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fzm/geometry/polygon.hpp"

namespace fzm::planner {

namespace {

std::string format_point(Vec2 p) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(2);
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

// get-close-to a door or cross it (a last get-close-to names a place instead).
bool is_door_step(const TopologicalMap& map, const PlanStep& step) {
  return (step.action == Action::kCross || step.action == Action::kGetCloseTo) &&
         map.find_gateway(step.object).has_value();
}

}  // namespace

void ExecutionParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ExecutionParams.") + name + " must be positive");
  };
  positive(via_tolerance_m, "via_tolerance_m");
  positive(final_tolerance_m, "final_tolerance_m");
  positive(max_speed_mps, "max_speed_mps");
  positive(door_speed_mps, "door_speed_mps");
  positive(blocked_radius_m, "blocked_radius_m");
  positive(opening_approach_m, "opening_approach_m");
  positive(door_tolerance_m, "door_tolerance_m");
  positive(obstacle_dwell_s, "obstacle_dwell_s");
  positive(obstacle_clear_s, "obstacle_clear_s");
  positive(obstacle_speed_mps, "obstacle_speed_mps");
  positive(obstacle_depth_m, "obstacle_depth_m");
  auto non_negative = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("ExecutionParams.") + name + " must not be negative");
  };
  non_negative(obstacle_radius_m, "obstacle_radius_m");
  non_negative(passage_margin_m, "passage_margin_m");
  if (door_retries < 0) throw std::invalid_argument("ExecutionParams.door_retries must not be negative");
  if (max_retries < 0) throw std::invalid_argument("ExecutionParams.max_retries must not be negative");
}

Executor::Executor(std::shared_ptr<const TopologicalMap> map, ExecutionParams params,
                   std::uint32_t first_goal_id)
    : map_(std::move(map)), params_(std::move(params)), next_goal_id_(first_goal_id) {
  if (!map_) throw std::invalid_argument("Executor: no map");
  params_.validate();
  // plan_subgoals checks its own parameters: fail here, at construction, not mid-mission.
  (void)plan_subgoals(LocalMap{}, {0.0, 0.0}, {0.0, 0.0}, params_.field);
}

std::optional<Pose2> Executor::sector_frame(std::size_t sector) const {
  const auto it = frames_.find(sector);
  if (it == frames_.end()) return std::nullopt;
  return it->second;
}

const LocalMap& Executor::local(std::size_t sector) {
  auto it = local_maps_.find(sector);
  if (it == local_maps_.end()) it = local_maps_.emplace(sector, local_map(*map_, sector)).first;
  return it->second;
}

std::string Executor::step_name() const {
  const PlanStep& s = plan_.steps[step_];
  return std::string(to_string(s.action)) + " " + s.object;
}

ExecutionOutput Executor::on_plan(const ExecPlan& plan) {
  ExecutionOutput out;
  // A plan is named by (epoch, request, revision): a restarted topological
  // level has a greater epoch and counts its revisions from 1 again.
  if (have_plan_ && plan.epoch < plan_.epoch) return out;  // an older instance's
  const bool new_epoch = have_plan_ && plan.epoch > plan_.epoch;
  const bool new_request = !have_plan_ || plan.request_id != plan_.request_id;
  if (!new_request && !new_epoch && plan.revision <= plan_.revision) return out;  // old news
  for (const PlanStep& s : plan.steps) {
    if (s.sector >= map_->sectors().size()) throw std::invalid_argument("ExecPlan: step sector out of range");
  }
  plan_ = plan;
  have_plan_ = true;
  step_ = 0;
  retries_ = 0;
  door_tries_ = 0;
  subgoals_.clear();
  holding_.reset();
  if (new_request) {
    frames_.clear();
    sector_.reset();
    leaving_.reset();
    obstacle_reported_.clear();
  }
  // Without a chain (a new request, or this level restarted mid-plan) the
  // robot may be anywhere along the plan: start where it is, not at step 0.
  resume_ = frames_.empty();
  resumed_at_ = 0;
  if (plan_.steps.empty()) {
    // Cancelled or failed upstairs: stop the robot.
    if (goal_ && goal_->active) cancel(out);
    phase_ = Phase::kIdle;
    return out;
  }
  if (!pose_) {
    phase_ = Phase::kWaitingForPose;
    return out;
  }
  start(out);
  return out;
}

void Executor::start(ExecutionOutput& out) {
  const std::size_t s0 = plan_.steps.front().sector;
  std::string error;
  if (frames_.count(s0) == 0 && !(sector_ && chain_to(s0, error))) {
    // The robot's initial localisation: the start sector's map frame.
    frames_[s0] = map_->sectors()[s0].frame;
  }
  if (resume_) {
    resume_ = false;
    step_ = localise_in_plan();
    resumed_at_ = step_;
  }
  enter_sector(plan_.steps[step_].sector);
  phase_ = Phase::kExecuting;
  enter_step(out);
}

std::size_t Executor::localise_in_plan() {
  // The plan's sectors chained from the first one, in the plan's order: the
  // first step (not a cross: that one starts before its door) whose sector
  // holds the robot is where it resumes; the steps of that sector it is
  // already past are skipped by enter_step as usual. A robot in none of
  // them (or not placed yet) starts at step 0, as before.
  // Frames chained here are kept only when the robot is found further on,
  // so a plan started at step 0 chains its frames as it always did.
  if (!pose_) return 0;
  const auto saved = frames_;
  for (std::size_t i = 0; i < plan_.steps.size(); ++i) {
    const PlanStep& step = plan_.steps[i];
    std::string error;
    if (i > 0 && !chain(plan_.steps[i - 1].sector, step.sector, i, error)) break;
    if (step.action == Action::kCross) continue;
    const Vec2 local = apply(inverse(frames_.at(step.sector)), pose_->position());
    if (point_in_polygon(local, map_->sectors()[step.sector].outline)) {
      if (i == 0) frames_ = saved;
      return i;
    }
  }
  frames_ = saved;
  return 0;
}

bool Executor::chain_to(std::size_t sector, std::string& error) {
  if (!sector_) {
    error = "the robot's sector is not known";
    return false;
  }
  return chain(*sector_, sector, step_, error);
}

bool Executor::chain(std::size_t from, std::size_t sector, std::size_t hint_step, std::string& error) {
  if (frames_.count(sector) != 0) return true;
  if (frames_.count(from) == 0) {
    error = "sector " + map_->sectors()[from].id + " is not placed yet";
    return false;
  }
  const PlanStep& step = plan_.steps[hint_step];
  // The gateway joining the two sectors: the step's own for a cross, else
  // the one nearest the robot (two openings may join the same sectors).
  std::optional<std::size_t> best;
  if (step.action == Action::kCross) best = map_->find_gateway(step.object);
  if (!best) {
    const Vec2 here = pose_ ? apply(inverse(frames_.at(from)), pose_->position()) : Vec2{};
    double best_d = std::numeric_limits<double>::infinity();
    for (const std::size_t g : map_->sectors()[from].gateways) {
      const Gateway& gw = map_->gateways()[g];
      const auto side = gw.side_in(from);
      if (!side || !gw.side_in(sector)) continue;
      const double d = distance(here, gw.sides[static_cast<std::size_t>(*side)].pose.position());
      if (d < best_d) {
        best_d = d;
        best = g;
      }
    }
  }
  if (!best) {
    error = "no gateway joins " + map_->sectors()[from].id + " and " + map_->sectors()[sector].id;
    return false;
  }
  const auto side = map_->gateways()[*best].side_in(from);
  if (!side || !map_->gateways()[*best].side_in(sector)) {
    error = map_->gateways()[*best].id + " does not join " + map_->sectors()[from].id + " and " +
            map_->sectors()[sector].id;
    return false;
  }
  // across() maps poses of `from` into `sector`: applied to from's origin it is T_sector<-from.
  const Pose2 to_from = map_->across(*best, *side, *map_->gateways()[*best].side_in(sector), Pose2{});
  frames_[sector] = compose(frames_.at(from), inverse(to_from));
  return true;
}

void Executor::enter_step(ExecutionOutput& out) {
  const PlanStep& step = plan_.steps[step_];
  std::string error;
  if (!chain_to(step.sector, error)) {
    fail(out, "cannot place " + map_->sectors()[step.sector].id + " in the odometry frame: " + error);
    return;
  }
  // Past an opening the robot is in the step's sector; a cross moves it there when done.
  if (step.action != Action::kCross) enter_sector(step.sector);
  if (check_closed(out)) return;
  if (check_obstacle(out)) return;
  if (already_past()) {
    // Nearer the next step's end than this one's (after a replan from a
    // doorway, or a goal short of the sector's approach point): nothing to do here.
    report(out, StepState::kDone, step_name() + ": already past it");
    ++step_;
    enter_step(out);
    return;
  }
  retries_ = 0;
  std::string note;
  subgoals_ = plan_step_subgoals(note);
  send_current(out);
  report(out, StepState::kActive, note.empty() ? step_name() : step_name() + ": " + note);
}

std::vector<Vec2> Executor::plan_step_subgoals(std::string& note) {
  const PlanStep& step = plan_.steps[step_];
  const Pose2& frame = frames_.at(step.sector);
  const Vec2 target = step.target.position();
  const Vec2 target_odom = apply(frame, target);
  // Crossing is one straight move through the doorway, from the sector before.
  if (step.action == Action::kCross || !pose_) return {target_odom};
  const Vec2 start = apply(inverse(frame), pose_->position());
  // A sector step that ends at an opening lines the robot up with it first:
  // a via point in front of the opening, on its normal, so the reactive level
  // passes it straight rather than cutting the corner beside it.
  std::optional<Vec2> line_up;
  for (const std::size_t g : map_->sectors()[step.sector].gateways) {
    const Gateway& gw = map_->gateways()[g];
    if (gw.kind != GatewayKind::kOpening) continue;
    const GatewaySide& side = gw.sides[static_cast<std::size_t>(*gw.side_in(step.sector))];
    if (distance(side.pose.position(), target) > 1e-6) continue;
    const Vec2 p = side.pose.position() + params_.opening_approach_m * geometry::heading(side.pose.theta);
    if (distance(start, target) > distance(p, target) + params_.via_tolerance_m) line_up = p;
  }
  const SubgoalPlan sub =
      plan_subgoals(local(step.sector), start, line_up ? *line_up : target, params_.field);
  if (!sub.reached) {
    // The local map is a priori knowledge; the reactive level may still find a way.
    note = "potential field: " + sub.reason + "; heading straight for the target";
    return {target_odom};
  }
  // Via points closer together than the via tolerance (the descent's wiggles
  // near a repelling target, an escape's first cells) would only make the
  // reactive level stop and turn: keep those at least that far apart, and the target.
  std::vector<Vec2> out;
  out.reserve(sub.subgoals.size());
  Vec2 last = start;
  const Vec2 end = line_up ? *line_up : target;
  for (std::size_t i = 0; i + 1 < sub.subgoals.size(); ++i) {
    if (distance(sub.subgoals[i], last) < params_.via_tolerance_m ||
        distance(sub.subgoals[i], end) < params_.via_tolerance_m)
      continue;
    last = sub.subgoals[i];
    out.push_back(apply(frame, last));
  }
  if (line_up) out.push_back(apply(frame, *line_up));
  out.push_back(target_odom);
  if (sub.escapes > 0) note = std::to_string(sub.escapes) + " local minimum escape(s)";
  return out;
}

void Executor::send_current(ExecutionOutput& out) {
  const PlanStep& step = plan_.steps[step_];
  LocalGoalCommand g;
  g.goal_id = next_goal_id_++;
  g.position = subgoals_.front();
  const bool final = last_step() && subgoals_.size() == 1;
  // In front of a door the robot must be lined up with it, not just near.
  const bool at_door =
      step.action == Action::kGetCloseTo && subgoals_.size() == 1 && is_door_step(*map_, step);
  g.tolerance_m = final     ? params_.final_tolerance_m
                  : at_door ? params_.door_tolerance_m
                            : params_.via_tolerance_m;
  g.stop_at_goal = final;
  g.max_speed_mps = is_door_step(*map_, step) ? params_.door_speed_mps : params_.max_speed_mps;
  g.active = true;
  goal_ = g;
  out.goals.push_back(g);
}

void Executor::cancel(ExecutionOutput& out) {
  LocalGoalCommand g;
  g.goal_id = next_goal_id_++;
  g.position = pose_ ? pose_->position() : Vec2{};
  g.active = false;
  goal_ = g;
  out.goals.push_back(g);
}

void Executor::report(ExecutionOutput& out, StepState state, std::string reason, std::string gateway) {
  StepReport r;
  r.epoch = plan_.epoch;
  r.request_id = plan_.request_id;
  r.revision = plan_.revision;
  r.step_index = static_cast<std::uint32_t>(step_);
  r.state = state;
  r.blocked_gateway = std::move(gateway);
  r.reason = std::move(reason);
  if (sector_ && frames_.count(*sector_) != 0) {
    r.sector = map_->sectors()[*sector_].id;
    if (pose_) r.pose = compose(inverse(frames_.at(*sector_)), *pose_);
  }
  out.reports.push_back(std::move(r));
}

void Executor::block(ExecutionOutput& out, const std::string& gateway, std::string reason, bool stop) {
  if (stop) cancel(out);
  subgoals_.clear();
  report(out, StepState::kBlocked, std::move(reason), gateway);
  phase_ = Phase::kWaitingForPlan;
}

void Executor::fail(ExecutionOutput& out, std::string reason) {
  cancel(out);
  subgoals_.clear();
  report(out, StepState::kFailed, std::move(reason));
  phase_ = Phase::kFailed;
}

bool Executor::check_closed(ExecutionOutput& out) {
  for (std::size_t i = step_; i < plan_.steps.size(); ++i) {
    const PlanStep& s = plan_.steps[i];
    if (!is_door_step(*map_, s) || closed_.count(s.object) == 0) continue;
    // Stop only in front of the closed door; a later one leaves the robot
    // going while the replan (a matter of milliseconds) comes back.
    const auto next = next_door();
    block(out, s.object, s.object + " is closed", !next || map_->gateways()[*next].id == s.object);
    return true;
  }
  return false;
}

bool Executor::check_strayed(ExecutionOutput& out) {
  if (!pose_ || !sector_) return false;
  // Off the route: a robot radius inside a neighbouring sector, so that its
  // whole footprint has left the route's sectors (on a gateway's line it is
  // only passing; a doorway's depth is the wall's).
  const double depth = params_.field.robot_radius_m;
  const auto deep_inside = [&](std::size_t sector, const Pose2& frame) {
    const Vec2 local = apply(inverse(frame), pose_->position());
    const auto& outline = map_->sectors()[sector].outline;
    return point_in_polygon(local, outline) && distance_to_boundary(outline, local) >= depth;
  };
  // Wholly inside the sector it entered: the one it left is off the route again.
  if (leaving_ && frames_.count(*sector_) != 0 && deep_inside(*sector_, frames_.at(*sector_)))
    leaving_.reset();
  // Where the plan may have the robot now: the sector it is known in, the
  // one it is leaving (a step ending at an opening is done within the via
  // tolerance of the opening's line, on either side of it, and the next step
  // may be skipped as already past), the step's sector (a cross's is the one
  // after the door) and the next step's.
  std::vector<std::size_t> route{*sector_, plan_.steps[step_].sector};
  if (leaving_) {
    route.push_back(*leaving_);
    // Just through a door whose far face opens onto two sectors (D1 onto J1
    // and C2): until the robot is wholly inside the one it entered, it may
    // still stand in the other one.
    for (const std::size_t g : map_->sectors()[*sector_].gateways) {
      const Gateway& gw = map_->gateways()[g];
      const auto side = gw.side_in(*sector_);
      if (gw.sides.size() == 3 && side && *side > 0)
        route.push_back(gw.sides[static_cast<std::size_t>(3 - *side)].sector);
    }
  }
  if (!last_step()) route.push_back(plan_.steps[step_ + 1].sector);
  const auto on_route = [&](std::size_t s) {
    return std::find(route.begin(), route.end(), s) != route.end();
  };
  std::optional<std::size_t> off, through;
  Pose2 off_frame;
  double best = std::numeric_limits<double>::infinity();
  for (const std::size_t from : route) {
    const auto known = frames_.find(from);
    if (known == frames_.end()) continue;
    for (const std::size_t g : map_->sectors()[from].gateways) {
      const Gateway& gw = map_->gateways()[g];
      const auto side = gw.side_in(from);
      for (std::size_t k = 0; k < gw.sides.size(); ++k) {
        const std::size_t other = gw.sides[k].sector;
        if (static_cast<int>(k) == *side || on_route(other)) continue;
        // T_odom<-other, chained through this gateway (kept if the robot is there).
        const Pose2 frame =
            compose(known->second, inverse(map_->across(g, *side, static_cast<int>(k), Pose2{})));
        if (!deep_inside(other, frame)) continue;
        // Two gateways may join the same sectors: the one nearest the robot is the way it went.
        const double d =
            distance(pose_->position(),
                     apply(known->second, gw.sides[static_cast<std::size_t>(*side)].pose.position()));
        if (d < best) {
          best = d;
          off = other;
          through = g;
          off_frame = frame;
        }
      }
    }
  }
  if (!off) return false;
  frames_.try_emplace(*off, off_frame);
  enter_sector(*off);
  // No gateway is blocked (the robot came through one): the topological
  // level plans again from where the robot is.
  block(out, "",
        "off the route: the robot is in " + map_->sectors()[*off].id + " (through " +
            map_->gateways()[*through].id + ") on " + step_name());
  return true;
}

void Executor::enter_sector(std::size_t sector) {
  if (sector_ && *sector_ != sector) leaving_ = *sector_;
  sector_ = sector;
}

std::optional<Vec2> Executor::target_of(std::size_t index) {
  const PlanStep& step = plan_.steps[index];
  const std::size_t from = plan_.steps[index - 1].sector;
  std::string error;
  if (!chain(from, step.sector, index, error)) return std::nullopt;
  return apply(frames_.at(step.sector), step.target.position());
}

bool Executor::already_past() {
  const PlanStep& step = plan_.steps[step_];
  if (!pose_ || last_step() || step.action == Action::kCross) return false;
  const auto next = target_of(step_ + 1);
  if (!next) return false;
  const Vec2 here = pose_->position();
  const Vec2 mine = apply(frames_.at(step.sector), step.target.position());
  return distance(here, *next) <= distance(here, mine);
}

std::optional<std::size_t> Executor::next_door() const {
  for (std::size_t i = step_; i < plan_.steps.size(); ++i) {
    if (is_door_step(*map_, plan_.steps[i])) return map_->find_gateway(plan_.steps[i].object);
  }
  return std::nullopt;
}

ExecutionOutput Executor::on_pose(const Pose2& odom) {
  ExecutionOutput out;
  pose_ = odom;
  if (phase_ == Phase::kWaitingForPose) {
    start(out);
  } else if (phase_ == Phase::kExecuting && check_strayed(out)) {
    // Reported; the replan comes back from the sector the robot is in.
  } else if (phase_ == Phase::kExecuting && goal_ && !subgoals_.empty() && reached(odom.position())) {
    advance(out);
  }
  return out;
}

ExecutionOutput Executor::on_nav_status(std::uint32_t goal_id, NavFeedback state) {
  ExecutionOutput out;
  if (phase_ != Phase::kExecuting || !goal_ || goal_id != goal_->goal_id || subgoals_.empty()) return out;
  if (state == NavFeedback::kArrived) {
    advance(out);
  } else if (state == NavFeedback::kStuck) {
    handle_stuck(out);
  }
  return out;
}

ExecutionOutput Executor::on_gateway_state(std::string_view gateway, bool open) {
  ExecutionOutput out;
  if (open) {
    if (auto it = closed_.find(gateway); it != closed_.end()) closed_.erase(it);
    return out;
  }
  closed_.emplace(gateway);
  if (running()) check_closed(out);
  return out;
}

bool Executor::reached(Vec2 p) const {
  const double d = distance(p, subgoals_.front());
  if (d <= goal_->tolerance_m) return true;
  // A via point before another one is passed when the robot has gone by it:
  // beyond the line through it across the path to the next one, and nearer
  // that one than to it (already_past()'s rule for step targets). The
  // reactive level going round an obstacle the map does not know keeps its
  // clearance from it, and a via point planned on the map may lie closer to
  // that obstacle than the via tolerance (exp4_as_written: 0.18 and 0.03 m
  // from the box; the robot went all round it at 0.7 m, docs/planner.md).
  if (subgoals_.size() > 1) {
    const Vec2 along = subgoals_[1] - subgoals_.front();
    if (dot(p - subgoals_.front(), along) >= 0.0 && distance(p, subgoals_[1]) < d) return true;
  }
  // In front of a door: near the target and on the door's axis (the robot
  // may have come closer to the door than the target) is lined up too.
  const PlanStep& step = plan_.steps[step_];
  if (step.action != Action::kGetCloseTo || subgoals_.size() != 1 || d > params_.via_tolerance_m)
    return false;
  const auto g = map_->find_gateway(step.object);
  if (!g) return false;
  const auto side = map_->gateways()[*g].side_in(step.sector);
  const auto frame = frames_.find(step.sector);
  if (!side || frame == frames_.end()) return false;
  const Pose2& door = map_->gateways()[*g].sides[static_cast<std::size_t>(*side)].pose;
  const Vec2 local = apply(inverse(compose(frame->second, door)), p);  // x along the normal, y along the door
  return std::abs(local.y) <= params_.door_tolerance_m && local.x >= -0.1;
}

void Executor::advance(ExecutionOutput& out) {
  subgoals_.erase(subgoals_.begin());
  if (!subgoals_.empty()) {
    send_current(out);
    return;
  }
  const PlanStep& step = plan_.steps[step_];
  if (step.action == Action::kCross) {
    enter_sector(step.sector);
    door_tries_ = 0;
  }
  report(out, StepState::kDone, step_name());
  if (last_step()) {
    phase_ = Phase::kFinished;
    return;
  }
  ++step_;
  enter_step(out);
}

void Executor::handle_stuck(ExecutionOutput& out) {
  const Vec2 here = pose_ ? pose_->position() : goal_->position;
  if (const auto door = next_door()) {
    const Gateway& gw = map_->gateways()[*door];
    // Stuck before a door the route must take although an obstacle stands
    // in it (no other route): wait for it, do not count it blocked again.
    if (obstacle_reported_.count(gw.id) != 0 && obstructed(*door) && !in_doorway(*door)) {
      hold(out, *door);
      return;
    }
    for (const GatewaySide& side : gw.sides) {
      const auto frame = frames_.find(side.sector);
      if (frame == frames_.end()) continue;
      const double d = distance(here, apply(frame->second, side.pose.position()));
      if (d <= params_.blocked_radius_m && door_tries_ < params_.door_retries) {
        // Maybe only a bad approach: line up in front of the door again, then try once more.
        ++door_tries_;
        std::size_t back = step_;
        while (back > 0 && plan_.steps[back].object == gw.id &&
               plan_.steps[back].action != Action::kGetCloseTo)
          --back;
        if (plan_.steps[back].action == Action::kGetCloseTo && plan_.steps[back].object == gw.id)
          step_ = back;
        std::string note;
        subgoals_ = plan_step_subgoals(note);
        send_current(out);
        report(out, StepState::kActive,
               step_name() + ": stuck " + std::to_string(d).substr(0, 3) + " m from " + gw.id +
                   ", approaching it again");
        return;
      }
      if (d <= params_.blocked_radius_m) {
        std::ostringstream why;
        why.setf(std::ios::fixed);
        why.precision(1);
        why << "the navigator is stuck " << d << " m from " << gw.id << " (" << step_name() << ")";
        block(out, gw.id, why.str());
        return;
      }
      break;  // both sides are the same place
    }
  }
  if (++retries_ > params_.max_retries) {
    fail(out, "the navigator is stuck at " + format_point(here) + " on step " + std::to_string(step_) + " (" +
                  step_name() + ") after " + std::to_string(params_.max_retries) + " retries");
    return;
  }
  std::string note;
  if (subgoals_.size() > 1) {
    // A via point the reactive level cannot reach (an obstacle the map does not know): skip it.
    subgoals_.erase(subgoals_.begin());
    note = "stuck: via point skipped";
  } else {
    subgoals_ = plan_step_subgoals(note);
    note = "stuck: sub-goals planned again from here" + (note.empty() ? "" : "; " + note);
  }
  send_current(out);
  report(out, StepState::kActive, step_name() + ": " + note);
}

std::optional<Pose2> Executor::door_frame(std::size_t gateway) const {
  // The door's pose in the odometry frame, from a side whose sector is
  // placed (the robot's first): x along the normal into that sector, y along the door.
  const Gateway& gw = map_->gateways()[gateway];
  std::optional<Pose2> out;
  for (const GatewaySide& side : gw.sides) {
    const auto frame = frames_.find(side.sector);
    if (frame == frames_.end()) continue;
    if (!out || (sector_ && side.sector == *sector_)) out = compose(frame->second, side.pose);
  }
  return out;
}

bool Executor::obstructs(std::size_t gateway, const TrackedObstacle& track) const {
  // Standing: by the tracker's flag and by its speed (a walker slowing down
  // keeps the flag until it is under half the tracker's threshold).
  if (track.moving || norm(track.velocity) > params_.obstacle_speed_mps) return false;
  const auto frame = door_frame(gateway);
  if (!frame) return false;
  const Vec2 local = apply(inverse(*frame), track.position);
  if (std::abs(local.x) > params_.obstacle_depth_m) return false;
  // Centred in the opening: a track centred on the door's edge or beyond is
  // the frame or the wall beside it, which the map already has (a jamb the
  // ring sees edge-on is tracked as a body at rest, and its cluster takes
  // in the wall's face and with it a wall's size: office d1_walker with the
  // navigator's approach cue held the robot before D1 for good on one).
  const double half = 0.5 * map_->gateways()[gateway].width_m;
  if (std::abs(local.y) >= half - params_.passage_margin_m) return false;
  // And leaving less of the opening free, on either side, than the robot needs to pass.
  const double r = std::max(params_.obstacle_radius_m, 0.5 * track.size_m);
  if (local.y - r >= half || local.y + r <= -half) return false;
  const double free = std::max(half - (local.y + r), (local.y - r) + half);
  return free < 2.0 * params_.field.robot_radius_m + params_.passage_margin_m;
}

bool Executor::in_doorway(std::size_t gateway) const {
  // The robot straddling the door's line: it is crossing, neither blocked nor held now.
  if (!pose_) return false;
  const auto frame = door_frame(gateway);
  if (!frame) return false;
  const Vec2 local = apply(inverse(*frame), pose_->position());
  return std::abs(local.x) < params_.field.robot_radius_m &&
         std::abs(local.y) <= 0.5 * map_->gateways()[gateway].width_m;
}

bool Executor::obstructed(std::size_t gateway) const {
  // A standing track in it for obstacle_clear_s: a return that stands out
  // for a scan or two (a jamb seen from a new angle) does not stop the robot.
  return std::any_of(standing_.begin(), standing_.end(), [this, gateway](const auto& s) {
    return s.second.gateway == gateway && tracks_time_s_ - s.second.since_s >= params_.obstacle_clear_s;
  });
}

void Executor::hold(ExecutionOutput& out, std::size_t gateway) {
  const bool already = phase_ == Phase::kHolding && holding_ == gateway;
  if (goal_ && goal_->active) cancel(out);
  subgoals_.clear();
  holding_ = gateway;
  phase_ = Phase::kHolding;
  obstructed_at_s_ = tracks_time_s_;
  if (already) return;
  const Gateway& gw = map_->gateways()[gateway];
  std::uint32_t id = 0;
  for (const auto& [track, s] : standing_)
    if (s.gateway == gateway) {
      id = track;
      break;
    }
  report(out, StepState::kActive,
         step_name() + ": waiting before " + gw.id + ": track " + std::to_string(id) +
             " stands in it and the route has no other way");
}

bool Executor::check_obstacle(ExecutionOutput& out) {
  const auto door = next_door();
  if (!door) return false;
  const Gateway& gw = map_->gateways()[*door];
  const PlanStep& step = plan_.steps[step_];
  if (obstacle_reported_.count(gw.id) != 0) {
    // Reported once and routed through again: the topological level has
    // no other way. Wait before it (from its get-close-to step on: the
    // robot stops about approach_m in front of the door) while a standing
    // track is in it, then go on.
    if (phase_ == Phase::kHolding) {
      // Clear for obstacle_clear_s: a track lost for a scan or two is no way through.
      if (obstructed(*door)) obstructed_at_s_ = tracks_time_s_;
      if (tracks_time_s_ - obstructed_at_s_ < params_.obstacle_clear_s) return true;
      holding_.reset();
      phase_ = Phase::kExecuting;
      report(out, StepState::kActive, step_name() + ": " + gw.id + " is clear: going on");
      enter_step(out);
      return true;
    }
    const bool at_door = step.object == gw.id && is_door_step(*map_, step);
    if (!at_door || !obstructed(*door) || in_doorway(*door)) return false;
    hold(out, *door);
    return true;
  }
  if (in_doorway(*door)) return false;
  const Standing* longest = nullptr;
  std::uint32_t longest_id = 0;
  for (const auto& [id, s] : standing_) {
    if (s.gateway != *door) continue;
    if (!longest || s.since_s < longest->since_s) {
      longest = &s;
      longest_id = id;
    }
  }
  if (!longest || tracks_time_s_ - longest->since_s < params_.obstacle_dwell_s) return false;
  std::ostringstream why;
  why.setf(std::ios::fixed);
  why.precision(1);
  why << obstacle_reason_prefix(gw.id) << ": track " << longest_id << " has stood at "
      << format_point(longest->position) << " for " << tracks_time_s_ - longest->since_s << " s ("
      << step_name() << ")";
  obstacle_reported_.insert(gw.id);
  block(out, gw.id, why.str());
  out.reports.back().obstacle = true;
  return true;
}

ExecutionOutput Executor::on_tracks(double time_s, const std::vector<TrackedObstacle>& tracks) {
  ExecutionOutput out;
  tracks_time_s_ = time_s;
  // Waiting for a replan (or done): what stood where is kept as it was.
  if (!running()) return out;
  const auto door = next_door();
  // Only tracks standing in the next door are kept, each with the time it
  // was first seen standing there; one that moved, left or was deleted starts again.
  std::map<std::uint32_t, Standing> now;
  if (door) {
    for (const TrackedObstacle& t : tracks) {
      if (!obstructs(*door, t)) continue;
      const auto before = standing_.find(t.id);
      const double since =
          before != standing_.end() && before->second.gateway == *door ? before->second.since_s : time_s;
      now[t.id] = Standing{*door, since, t.position};
    }
  }
  standing_ = std::move(now);
  check_obstacle(out);
  return out;
}

}  // namespace fzm::planner
