#pragma once
// The simulator's side of the navigator's contract, played by the
// conformance kit (fzm conform navigator, tests/navigator/dds_test.cpp):
// publishes the clock, goals, states and scans; collects the navigator's
// commands, statuses, step acks and heartbeats. Runs in the calling process
// over the project's factory, on the caller's own domain.
//
// Two modes:
// - Protocol::kLegacy (the default): clocks without a manifest and unstamped
//   samples, each sent once, as a driver without the lockstep protocol does
//   (docs/sim.md: such a clock gates nothing); the tests written with it
//   check that such a driver still works.
// - Protocol::kLockstep: as fzm-sim (docs/sim.md, "Lockstep protocol"):
//   goals and states stamped with origins (writer "sim"), every Clock{k}
//   naming the participants and the manifest (the participants' acked
//   outputs and its own stamps), and lockstep_step() re-sending step k's
//   states and scans every 0.25 s until every robot's command and every
//   participant's ack for step k have come.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fzm/dds/lockstep_msg.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/lockstep/lockstep.hpp"

namespace fzm::conform {

namespace msg = fzm::msg;
namespace topics = fzm::dds::topics;

class FakeSim {
 public:
  enum class Protocol { kLegacy, kLockstep };

  explicit FakeSim(int domain, Protocol protocol = Protocol::kLegacy,
                   std::vector<std::string> participants = {"navigator"})
      : protocol_(protocol),
        participants_(std::move(participants)),
        participant_({.domain_id = domain, .name = "navigator-test-sim"}),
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
                {.depth = 1000}),
        ack_(participant_, topics::kStepAck,
             [this](const msg::StepAck& a, const dds::SampleMeta&) {
               std::lock_guard lock(m_);
               acks_[{a.participant().to_string(), a.step()}].push_back(a);
               outputs_.merge(dds::from_msg(a.outputs()));
               cv_.notify_all();
             },
             {.depth = 1000}),
        heartbeat_(participant_, topics::kHeartbeat, [this](const msg::Heartbeat& h, const dds::SampleMeta&) {
          std::lock_guard lock(m_);
          heartbeats_.insert(h.name().to_string());
        }) {}

  bool lockstep() const { return protocol_ == Protocol::kLockstep; }

  // The navigator reads state, scan and goal and writes commands and status.
  bool wait_matched(std::chrono::milliseconds timeout) {
    return state_.wait_for_matched(1, timeout) && scan_.wait_for_matched(1, timeout) &&
           goal_.wait_for_matched(1, timeout) && cmd_.wait_for_matched(1, timeout) &&
           status_.wait_for_matched(1, timeout) && (!lockstep() || ack_.wait_for_matched(1, timeout));
  }

  // Lockstep: the next clocks' manifests list `mark` as written, whether or
  // not anything was (a participant's output that never arrives).
  void list_output(const lockstep::Mark& mark) {
    std::lock_guard lock(m_);
    outputs_.merge({mark});
  }

  void clock(std::uint64_t step, bool running = true) {
    msg::Clock c;
    c.step(step);
    c.sim_time_ns(static_cast<std::int64_t>(step) * 50'000'000);
    c.dt_s(0.05);
    c.mode(msg::CLOCK_MODE_LOCKSTEP);
    c.running(running);
    if (lockstep()) {
      // The manifest of step k: the participants' outputs up to their
      // answers to step k-1, and this simulator's own stamps up to step k's
      // data (stamp the states first: state_origin()).
      lockstep::Manifest m;
      {
        std::lock_guard lock(m_);
        m = outputs_;
      }
      m.merge(ledger_.marks());
      for (const auto& p : participants_) c.participants().push_back(p);
      c.manifest(dds::to_msg(m.marks()));
    }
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
    // Stamped as written before the next step began (fzm-sim stamps the
    // scenario's goals step 0): the next clock's manifest names it.
    if (lockstep()) g.origin(dds::to_msg(ledger_.stamp(topics::kLocalGoal.spec.name, robot, step_)));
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
    if (lockstep()) s.origin(dds::to_msg(state_origin(robot, step)));
    state_.write(s);
  }

  // Lockstep: the origin of `robot`'s state for step k, stamped once per
  // step (a re-send keeps its seq, and readers drop it as a repeat).
  lockstep::Origin state_origin(const std::string& robot, std::uint64_t k) {
    const auto it = state_origins_.find(robot);
    if (it != state_origins_.end() && it->second.step == k) return it->second;
    return state_origins_[robot] = ledger_.stamp(topics::kMobileState.spec.name, robot, k);
  }

  struct RobotInput;
  // Lockstep: plays step k as fzm-sim does: stamps every robot's state,
  // writes Clock{k} with its manifest, the states and scans (a scan left
  // out with `drop_first_scan` stands for a sample lost to a one-sided
  // match), then re-sends states and scans every 0.25 s until every robot's
  // command and every participant's ack for step k are in, at most
  // `timeout`. True when the step was answered; `resends` counts re-sends.
  bool lockstep_step(std::uint64_t k, const std::vector<RobotInput>& robots,
                     std::chrono::milliseconds timeout, bool drop_first_scan = false, int* resends = nullptr);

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

  // Lockstep: the acks of `participant` for step k.
  std::vector<msg::StepAck> acks(const std::string& participant, std::uint64_t k) {
    std::lock_guard lock(m_);
    const auto it = acks_.find({participant, k});
    return it == acks_.end() ? std::vector<msg::StepAck>{} : it->second;
  }

  dds::Participant& participant() { return participant_; }

  // The names in the heartbeats heard so far.
  std::set<std::string> heartbeat_names() {
    std::lock_guard lock(m_);
    return heartbeats_;
  }

  // Which of the contract's endpoints are matched, and which saw an
  // incompatible QoS offer or request: "fzm/mobile/state: matched" lines.
  std::string endpoint_report() const {
    std::ostringstream out;
    const auto line = [&out](std::string_view topic, std::size_t matched, std::uint64_t incompatible) {
      out << topic << ": " << (matched > 0 ? "matched" : "NOT matched");
      if (incompatible > 0) out << ", incompatible QoS seen " << incompatible << " time(s)";
      out << "\n";
    };
    line(topics::kMobileState.spec.name, state_.events().matched, state_.events().incompatible_qos);
    line(topics::kRangeScan.spec.name, scan_.events().matched, scan_.events().incompatible_qos);
    line(topics::kLocalGoal.spec.name, goal_.events().matched, goal_.events().incompatible_qos);
    line(topics::kClock.spec.name, clock_.events().matched, clock_.events().incompatible_qos);
    line(topics::kDriveCommand.spec.name, cmd_.events().matched, cmd_.events().incompatible_qos);
    line(topics::kNavStatus.spec.name, status_.events().matched, status_.events().incompatible_qos);
    if (lockstep()) line(topics::kStepAck.spec.name, ack_.events().matched, ack_.events().incompatible_qos);
    return out.str();
  }

 private:
  Protocol protocol_;
  std::vector<std::string> participants_;
  lockstep::OutputLedger ledger_{std::string(lockstep::kSimulator)};
  lockstep::Manifest outputs_;  // guarded by m_
  std::uint64_t step_ = 0;      // the step being played (goals are stamped with it)
  std::map<std::string, lockstep::Origin> state_origins_;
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
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::StepAck>> acks_;
  dds::Reader<msg::StepAck> ack_;
  std::set<std::string> heartbeats_;  // guarded by m_
  dds::Reader<msg::Heartbeat> heartbeat_;
};

struct FakeSim::RobotInput {
  std::string id;
  Pose pose;
  std::vector<float> ranges;  // empty: nothing in range
};

inline bool FakeSim::lockstep_step(std::uint64_t k, const std::vector<RobotInput>& robots,
                                   std::chrono::milliseconds timeout, bool drop_first_scan, int* resends) {
  step_ = k;
  for (const auto& r : robots) state_origin(r.id, k);
  clock(k);
  const auto send = [&](bool with_scans) {
    for (const auto& r : robots) {
      state(r.id, k, r.pose);
      if (with_scans) scan(r.id, k, r.ranges);
    }
  };
  send(!drop_first_scan);
  const auto answered = [&] {
    for (const auto& r : robots)
      if (commands_.count({r.id, k}) == 0) return false;
    for (const auto& p : participants_)
      if (acks_.count({p, k}) == 0) return false;
    return true;
  };
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(m_);
  while (!answered()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    if (!cv_.wait_for(
            lock,
            std::min<std::chrono::steady_clock::duration>(deadline - now, std::chrono::milliseconds(250)),
            answered)) {
      lock.unlock();
      send(true);
      if (resends) ++*resends;
      lock.lock();
    }
  }
  return true;
}

}  // namespace fzm::conform
