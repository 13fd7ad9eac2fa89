#pragma once
// The simulator's side of the navigator's contract, played by the test:
// publishes the clock, goals, states and scans; collects the navigator's
// commands and statuses per (robot, step). Runs in the test process over the
// project's factory, on the test's own domain.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fzm/dds/participant.hpp"

namespace fzm::navigator::testing {

namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;

class FakeSim {
 public:
  explicit FakeSim(int domain)
      : participant_({.domain_id = domain, .name = "navigator-test-sim"}),
        clock_(participant_, topics::kClock),
        goal_(participant_, topics::kLocalGoal),
        state_(participant_, topics::kMobileState),
        scan_(participant_, topics::kRangeScan),
        cmd_(participant_, topics::kDriveCommand,
             [this](const msg::DriveCommand& c, const dds::SampleMeta&) {
               std::lock_guard lock(m_);
               commands_[{c.robot_id().to_string(), c.step()}].push_back(c);
               cv_.notify_all();
             },
             {.depth = 1000}),
        status_(participant_, topics::kNavStatus,
                [this](const msg::NavigationStatus& s, const dds::SampleMeta&) {
                  std::lock_guard lock(m_);
                  statuses_[{s.robot_id().to_string(), s.step()}].push_back(s);
                  cv_.notify_all();
                },
                {.depth = 1000}) {}

  // The navigator reads state, scan and goal and writes commands and status.
  bool wait_matched(std::chrono::milliseconds timeout) {
    return state_.wait_for_matched(1, timeout) && scan_.wait_for_matched(1, timeout) &&
           goal_.wait_for_matched(1, timeout) && cmd_.wait_for_matched(1, timeout) &&
           status_.wait_for_matched(1, timeout);
  }

  void clock(std::uint64_t step, bool running = true) {
    msg::Clock c;
    c.step(step);
    c.sim_time_ns(static_cast<std::int64_t>(step) * 50'000'000);
    c.dt_s(0.05);
    c.mode(msg::CLOCK_MODE_LOCKSTEP);
    c.running(running);
    clock_.write(c);
  }

  void goal(const std::string& robot, std::uint32_t id, double x, double y, bool active = true) {
    msg::LocalGoal g;
    g.robot_id(robot);
    g.goal_id(id);
    g.position().x_m(x);
    g.position().y_m(y);
    g.tolerance_m(0.3);
    g.max_speed_mps(0.5);
    g.stop_at_goal(true);
    g.active(active);
    goal_.write(g);
  }

  struct Pose {
    double x = 0, y = 0, theta = 0, speed = 0;
  };

  void state(const std::string& robot, std::uint64_t step, const Pose& p) {
    msg::MobileState s;
    s.robot_id(robot);
    s.step(step);
    s.stamp_ns(static_cast<std::int64_t>(step) * 50'000'000);
    s.pose().x_m(p.x);
    s.pose().y_m(p.y);
    s.pose().theta_rad(p.theta);
    s.speed_mps(p.speed);
    state_.write(s);
  }

  // A 16-beam ring from 0, CCW; `ranges` empty = nothing in range.
  void scan(const std::string& robot, std::uint64_t step, std::vector<float> ranges = {}) {
    if (ranges.empty()) ranges.assign(16, std::numeric_limits<float>::infinity());
    msg::RangeScan s;
    s.robot_id(robot);
    s.step(step);
    s.stamp_ns(static_cast<std::int64_t>(step) * 50'000'000);
    s.angle_min_rad(0.0f);
    s.angle_increment_rad(static_cast<float>(2 * std::numbers::pi / static_cast<double>(ranges.size())));
    s.range_min_m(0.02f);
    s.range_max_m(5.0f);
    s.ranges_m(std::move(ranges));
    scan_.write(s);
  }

  void step(const std::string& robot, std::uint64_t k, const Pose& p, std::vector<float> ranges = {},
            bool scan_first = false) {
    if (scan_first) {
      scan(robot, k, ranges);
      state(robot, k, p);
    } else {
      state(robot, k, p);
      scan(robot, k, std::move(ranges));
    }
  }

  std::optional<msg::DriveCommand> command(const std::string& robot, std::uint64_t k,
                                           std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    const auto key = std::make_pair(robot, k);
    if (!cv_.wait_for(lock, timeout, [&] { return commands_.count(key) > 0; })) return std::nullopt;
    return commands_[key].front();
  }

  std::optional<msg::NavigationStatus> status(const std::string& robot, std::uint64_t k,
                                              std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    const auto key = std::make_pair(robot, k);
    if (!cv_.wait_for(lock, timeout, [&] { return statuses_.count(key) > 0; })) return std::nullopt;
    return statuses_[key].front();
  }

  std::vector<msg::DriveCommand> all_commands(const std::string& robot, std::uint64_t k) {
    std::lock_guard lock(m_);
    const auto it = commands_.find({robot, k});
    return it == commands_.end() ? std::vector<msg::DriveCommand>{} : it->second;
  }
  std::vector<msg::NavigationStatus> all_statuses(const std::string& robot, std::uint64_t k) {
    std::lock_guard lock(m_);
    const auto it = statuses_.find({robot, k});
    return it == statuses_.end() ? std::vector<msg::NavigationStatus>{} : it->second;
  }

  std::size_t commands_for(const std::string& robot) {
    std::lock_guard lock(m_);
    std::size_t n = 0;
    for (const auto& [key, v] : commands_) n += key.first == robot ? v.size() : 0;
    return n;
  }

  std::size_t commands_at(const std::string& robot, std::uint64_t k) {
    std::lock_guard lock(m_);
    const auto it = commands_.find({robot, k});
    return it == commands_.end() ? 0 : it->second.size();
  }

  dds::Participant& participant() { return participant_; }

 private:
  dds::Participant participant_;
  dds::Writer<msg::Clock> clock_;
  dds::Writer<msg::LocalGoal> goal_;
  dds::Writer<msg::MobileState> state_;
  dds::Writer<msg::RangeScan> scan_;
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::DriveCommand>> commands_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::NavigationStatus>> statuses_;
  dds::Reader<msg::DriveCommand> cmd_;
  dds::Reader<msg::NavigationStatus> status_;
};

}  // namespace fzm::navigator::testing
