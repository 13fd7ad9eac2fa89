#pragma once
// Plays the simulator and the navigator for fzm-planner's DDS tests: point
// robots that move a fixed stride per tick straight towards their active
// LocalGoal, publishing MobileState and NavigationStatus, and a world topic
// whose door states a test can change. Also records what the planner
// publishes. Everything the callbacks touch is guarded by `mutex`.

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "fzm/dds/participant.hpp"

namespace fzm::planner::testing {

class FakeRobots {
 public:
  explicit FakeRobots(int domain)
      : participant_({.domain_id = domain, .name = "fake-robots"}),
        state_(participant_, dds::topics::kMobileState),
        nav_(participant_, dds::topics::kNavStatus),
        world_(participant_, dds::topics::kWorld),
        request_(participant_, dds::topics::kNavRequest),
        goal_reader_(participant_, dds::topics::kLocalGoal,
                     [this](const msg::LocalGoal& g, const dds::SampleMeta&) {
                       std::lock_guard lock(mutex);
                       goals[g.robot_id().to_string()].push_back(g);
                     }),
        plan_reader_(participant_, dds::topics::kPlan,
                     [this](const msg::Plan& p, const dds::SampleMeta&) {
                       std::lock_guard lock(mutex);
                       plans[p.robot_id().to_string()].push_back(p);
                     }),
        status_reader_(participant_, dds::topics::kMissionStatus,
                       [this](const msg::MissionStatus& s, const dds::SampleMeta&) {
                         std::lock_guard lock(mutex);
                         statuses[s.robot_id().to_string()].push_back(s);
                       }),
        step_reader_(participant_, dds::topics::kStepStatus,
                     [this](const msg::StepStatus& s, const dds::SampleMeta&) {
                       std::lock_guard lock(mutex);
                       steps[s.robot_id().to_string()].push_back(s);
                     }),
        map_reader_(participant_, dds::topics::kTopologicalMap,
                    [this](const msg::TopologicalMap& m, const dds::SampleMeta&) {
                      std::lock_guard lock(mutex);
                      map = m;
                    }) {}

  dds::Participant& participant() { return participant_; }

  void add_robot(const std::string& id, double x, double y, double theta) { robots_[id] = {x, y, theta}; }

  // Waits until the planner's endpoints (of both levels, possibly in two processes) match ours.
  bool wait_matched(std::chrono::milliseconds timeout) {
    return state_.wait_for_matched(1, timeout) && nav_.wait_for_matched(1, timeout) &&
           request_.wait_for_matched(1, timeout) && goal_reader_.wait_for_matched(1, timeout) &&
           status_reader_.wait_for_matched(1, timeout);
  }

  void request(const std::string& robot, std::uint32_t id, const std::string& place, bool cancel = false) {
    msg::NavigationRequest r;
    r.robot_id(robot);
    r.request_id(id);
    r.goal_place(place);
    r.cancel(cancel);
    request_.write(r);
  }

  void set_gateway(const std::string& id, bool open) {
    gateways_[id] = open;
    msg::WorldObstacles w;
    w.step(step_);
    for (const auto& [gid, o] : gateways_) {
      msg::GatewayState g;
      g.id(gid);
      g.kind(msg::GATEWAY_DOOR);
      g.open(o);
      w.gateways().push_back(g);
    }
    world_.write(w);
  }

  // One tick: every robot moves towards its newest active goal and reports.
  void tick(double stride = 0.05) {
    ++step_;
    for (auto& [id, r] : robots_) {
      std::optional<msg::LocalGoal> goal;
      {
        std::lock_guard lock(mutex);
        auto it = goals.find(id);
        if (it != goals.end() && !it->second.empty()) goal = it->second.back();
      }
      msg::NavState state = msg::NAV_IDLE;
      double to_go = 0.0;
      if (goal && goal->active()) {
        const double dx = goal->position().x_m() - r.x;
        const double dy = goal->position().y_m() - r.y;
        to_go = std::hypot(dx, dy);
        if (to_go > 1e-9) {
          const double k = std::min(1.0, stride / to_go);
          r.x += k * dx;
          r.y += k * dy;
          r.theta = std::atan2(dy, dx);
          path[id].push_back({r.x, r.y});
        }
        to_go = std::hypot(goal->position().x_m() - r.x, goal->position().y_m() - r.y);
        state = to_go <= goal->tolerance_m() ? msg::NAV_ARRIVED : msg::NAV_MOVING;
      }
      msg::MobileState s;
      s.robot_id(id);
      s.step(step_);
      s.stamp_ns(static_cast<long long>(step_) * 50'000'000LL);
      s.pose().x_m(r.x);
      s.pose().y_m(r.y);
      s.pose().theta_rad(r.theta);
      state_.write(s);
      msg::NavigationStatus n;
      n.robot_id(id);
      n.step(step_);
      n.goal_id(goal ? goal->goal_id() : 0);
      n.state(state);
      n.distance_to_goal_m(to_go);
      n.nearest_obstacle_m(INFINITY);
      nav_.write(n);
    }
  }

  std::optional<msg::MissionStatus> last_status(const std::string& robot) {
    std::lock_guard lock(mutex);
    auto it = statuses.find(robot);
    if (it == statuses.end() || it->second.empty()) return std::nullopt;
    return it->second.back();
  }

  bool ended(const std::string& robot) {
    const auto s = last_status(robot);
    return s && (s->state() == msg::MISSION_ARRIVED || s->state() == msg::MISSION_FAILED ||
                 s->state() == msg::MISSION_CANCELLED);
  }

  // Ticks every `period` until `done` holds or `timeout` passes; `each` runs before every tick.
  template <class Done, class Each>
  bool run(Done done, Each each, std::chrono::milliseconds timeout,
           std::chrono::milliseconds period = std::chrono::milliseconds(2)) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      if (done()) return true;
      each();
      tick();
      std::this_thread::sleep_for(period);
    }
    return done();
  }

  struct Pose {
    double x = 0.0, y = 0.0, theta = 0.0;
  };
  Pose pose(const std::string& robot) const { return robots_.at(robot); }

  std::mutex mutex;  // guards the records below
  std::map<std::string, std::vector<msg::LocalGoal>> goals;
  std::map<std::string, std::vector<msg::Plan>> plans;
  std::map<std::string, std::vector<msg::MissionStatus>> statuses;
  std::map<std::string, std::vector<msg::StepStatus>> steps;
  std::optional<msg::TopologicalMap> map;
  std::map<std::string, std::vector<std::pair<double, double>>> path;  // the test thread only

 private:
  dds::Participant participant_;
  dds::Writer<msg::MobileState> state_;
  dds::Writer<msg::NavigationStatus> nav_;
  dds::Writer<msg::WorldObstacles> world_;
  dds::Writer<msg::NavigationRequest> request_;
  dds::Reader<msg::LocalGoal> goal_reader_;
  dds::Reader<msg::Plan> plan_reader_;
  dds::Reader<msg::MissionStatus> status_reader_;
  dds::Reader<msg::StepStatus> step_reader_;
  dds::Reader<msg::TopologicalMap> map_reader_;
  std::map<std::string, Pose> robots_;
  std::map<std::string, bool> gateways_;
  unsigned long long step_ = 0;
};

}  // namespace fzm::planner::testing
