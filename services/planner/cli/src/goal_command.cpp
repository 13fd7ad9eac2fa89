#include "fzm/planner/goal_command.hpp"

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <sstream>
#include <variant>

#include "fzm/dds/participant.hpp"

namespace fzm::planner {

namespace {

std::string percent(double progress) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(0) << 100.0 * progress << " %";
  return s.str();
}

const char* action_name(msg::PlanAction a) {
  switch (a) {
    case msg::ACTION_FOLLOW_CORRIDOR:
      return "follow-corridor";
    case msg::ACTION_TRAVERSE_JUNCTION:
      return "traverse-junction";
    case msg::ACTION_TRAVERSE_ROOM:
      return "traverse-room";
    case msg::ACTION_GET_CLOSE_TO:
      return "get-close-to";
    case msg::ACTION_CROSS:
      return "cross";
  }
  return "?";
}

MissionState state_of(msg::MissionState s) {
  switch (s) {
    case msg::MISSION_IDLE:
      return MissionState::kIdle;
    case msg::MISSION_PLANNING:
      return MissionState::kPlanning;
    case msg::MISSION_EXECUTING:
      return MissionState::kExecuting;
    case msg::MISSION_ARRIVED:
      return MissionState::kArrived;
    case msg::MISSION_FAILED:
      return MissionState::kFailed;
    case msg::MISSION_CANCELLED:
      return MissionState::kCancelled;
    case msg::MISSION_PAUSED:
      return MissionState::kPaused;
  }
  return MissionState::kFailed;
}

}  // namespace

MissionFollower::MissionFollower(std::string robot, std::uint32_t request_id)
    : robot_(std::move(robot)), request_id_(request_id) {}

std::vector<std::string> MissionFollower::on_plan(const std::string& robot, const PlanSummary& plan) {
  if (robot != robot_ || plan.request_id != request_id_ || exit_) return {};
  // (epoch, revision): a restarted topological level counts its revisions from 1 again.
  if (plan.epoch < epoch_ || (plan.epoch == epoch_ && plan.revision <= revision_)) return {};
  epoch_ = plan.epoch;
  revision_ = plan.revision;
  steps_ = plan.steps;
  if (plan.steps.empty()) return {};  // a stop: the status says why
  std::vector<std::string> lines;
  std::ostringstream head;
  head << "plan revision " << plan.revision << ": " << plan.steps.size() << " steps, " << std::fixed
       << std::setprecision(1) << plan.total_cost_m << " m";
  if (!plan.blocked.empty()) {
    head << " (blocked:";
    for (const auto& b : plan.blocked) head << " " << b;
    head << ")";
  }
  lines.push_back(head.str());
  for (std::size_t i = 0; i < plan.steps.size(); ++i)
    lines.push_back("  " + std::to_string(i + 1) + ". " + plan.steps[i]);
  return lines;
}

std::vector<std::string> MissionFollower::on_status(const MissionStatusReport& s) {
  if (s.robot_id != robot_ || s.request_id != request_id_ || exit_ || s.epoch < epoch_) return {};
  const bool changed = !last_ || last_->state != s.state || last_->current_step != s.current_step ||
                       last_->replans != s.replans;
  last_ = s;
  std::vector<std::string> lines;
  switch (s.state) {
    case MissionState::kArrived:
      exit_ = kGoalArrived;
      lines.push_back("arrived: " + s.reason + " (" + std::to_string(s.replans) + " replan(s))");
      return lines;
    case MissionState::kFailed:
      exit_ = kGoalFailed;
      lines.push_back("failed: " + s.reason);
      return lines;
    case MissionState::kCancelled:
      exit_ = kGoalCancelled;
      lines.push_back("cancelled: " + s.reason);
      return lines;
    default:
      break;
  }
  if (!changed) return lines;
  std::ostringstream l;
  l << "[" << to_string(s.state) << "]";
  if (s.state == MissionState::kExecuting && s.step_count > 0) {
    const std::size_t i = std::min<std::size_t>(s.current_step, s.step_count - 1);
    l << " step " << (i + 1) << "/" << s.step_count;
    if (i < steps_.size()) l << " " << steps_[i];
    l << " in " << s.current_sector << ", " << percent(s.progress);
    if (s.replans > 0) l << ", " << s.replans << " replan(s)";
  } else if (!s.reason.empty()) {
    l << " " << s.reason;
  }
  lines.push_back(l.str());
  return lines;
}

int run_goal_command(const GoalCommandOptions& options, std::ostream& out, std::ostream& err) {
  using Clock = std::chrono::steady_clock;
  std::uint32_t request_id = options.request_id;
  if (request_id == 0) {
    const auto now = std::chrono::system_clock::now().time_since_epoch();
    request_id =
        static_cast<std::uint32_t>(std::chrono::duration_cast<std::chrono::milliseconds>(now).count()) ^
        (static_cast<std::uint32_t>(::getpid()) << 16);
    if (request_id == 0) request_id = 1;
  }
  try {
    dds::Participant participant({.domain_id = options.domain, .name = "fzm-goal"});
    // Callbacks only queue samples; this thread prints.
    std::mutex mutex;
    std::condition_variable cv;
    std::deque<std::variant<msg::Plan, msg::MissionStatus>> inbox;
    auto queue = [&](auto sample) {
      {
        std::lock_guard lock(mutex);
        inbox.emplace_back(std::move(sample));
      }
      cv.notify_one();
    };
    dds::Reader<msg::Plan> plans(participant, dds::topics::kPlan,
                                 [&](const msg::Plan& p, const dds::SampleMeta&) { queue(p); });
    dds::Reader<msg::MissionStatus> statuses(
        participant, dds::topics::kMissionStatus,
        [&](const msg::MissionStatus& s, const dds::SampleMeta&) { queue(s); });
    dds::Writer<msg::NavigationRequest> requests(participant, dds::topics::kNavRequest);
    const auto discovery =
        std::chrono::milliseconds(static_cast<long long>(options.discovery_timeout_s * 1000));
    if (!requests.wait_for_matched(1, discovery)) {
      err << "fzm goal: no planner reads fzm/mission/request on domain " << participant.domain_id()
          << " (waited " << options.discovery_timeout_s << " s)\n";
      return kGoalTimeout;
    }
    // Plan and status are TRANSIENT_LOCAL: matching later than the request still delivers them.
    msg::NavigationRequest r;
    r.robot_id(options.robot);
    r.request_id(request_id);
    r.goal_place(options.place);
    r.has_pose(options.pose.has_value());
    if (options.pose) {
      r.pose().x_m(options.pose->x);
      r.pose().y_m(options.pose->y);
      r.pose().theta_rad(options.pose->theta);
    }
    r.cancel(options.cancel);
    if (!requests.write(r)) {
      err << "fzm goal: the request could not be written\n";
      return kGoalTimeout;
    }
    if (options.cancel) {
      out << "fzm goal: cancel sent for " << options.robot << "\n";
    } else {
      out << "fzm goal: " << options.robot << " -> " << options.place << " (request " << request_id << ")\n";
    }
    out.flush();
    // A cancel is answered with the cancelled mission's status, whose request id is the old one.
    std::optional<MissionFollower> follower;
    if (!options.cancel) follower.emplace(options.robot, request_id);
    const auto deadline =
        options.timeout_s > 0.0
            ? Clock::now() + std::chrono::milliseconds(static_cast<long long>(options.timeout_s * 1000))
            : Clock::time_point::max();
    const auto cancel_deadline = Clock::now() + std::chrono::seconds(5);
    while (true) {
      std::deque<std::variant<msg::Plan, msg::MissionStatus>> batch;
      {
        std::unique_lock lock(mutex);
        cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return !inbox.empty(); });
        batch.swap(inbox);
      }
      for (const auto& item : batch) {
        std::vector<std::string> lines;
        if (const auto* p = std::get_if<msg::Plan>(&item)) {
          if (!follower) continue;
          PlanSummary s{p->request_id(), p->revision(), {}, p->total_cost_m(), {}, p->epoch()};
          for (const auto& step : p->steps())
            s.steps.push_back(std::string(action_name(step.action())) + " " + step.object_id());
          s.blocked.assign(p->blocked_gateways().begin(), p->blocked_gateways().end());
          lines = follower->on_plan(p->robot_id().to_string(), s);
        } else {
          const auto& m = std::get<msg::MissionStatus>(item);
          if (!follower) {
            if (m.robot_id().to_string() == options.robot && m.state() == msg::MISSION_CANCELLED) {
              out << "cancelled: " << m.reason() << "\n";
              return kGoalArrived;
            }
            continue;
          }
          MissionStatusReport s{m.robot_id().to_string(),
                                m.request_id(),
                                state_of(m.state()),
                                m.current_step(),
                                m.step_count(),
                                m.progress(),
                                m.replans(),
                                m.current_sector(),
                                m.reason(),
                                m.epoch()};
          lines = follower->on_status(s);
        }
        for (const auto& l : lines) out << l << "\n";
        out.flush();
        if (follower && follower->exit_code()) return *follower->exit_code();
      }
      const auto now = Clock::now();
      if (!follower && now >= cancel_deadline) {
        err << "fzm goal: no mission of " << options.robot << " was cancelled (none running?)\n";
        return kGoalFailed;
      }
      if (now >= deadline) {
        err << "fzm goal: the mission did not end within " << options.timeout_s << " s\n";
        return kGoalTimeout;
      }
    }
  } catch (const std::exception& e) {
    err << "fzm goal: " << e.what() << "\n";
    return kGoalTimeout;
  }
}

}  // namespace fzm::planner
