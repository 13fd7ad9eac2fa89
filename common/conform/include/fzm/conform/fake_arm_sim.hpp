#pragma once
// The simulator's side of the arm controller's contract, played by the
// conformance kit (fzm conform arm, tests/arm/node_test.cpp): publishes the
// clock, arm targets, robot descriptions, arm states and link proximities;
// collects the controller's joint commands, statuses, safety events and
// heartbeats. Runs in the calling process over the project's factory, on the
// caller's own domain (docs/arm.md, "Contract").
//
// Two modes:
// - Protocol::kLegacy (the default): unstamped samples, each sent once, no
//   clock unless a clause writes one, as a driver without the lockstep
//   protocol does (the controller then answers samples as they come and
//   keeps its wall-clock input deadline).
// - Protocol::kLockstep: as fzm-sim (docs/sim.md, "Lockstep protocol"):
//   targets and states stamped with origins (writer "sim"), every Clock{k}
//   carrying the manifest (the simulator's own stamps up to step k's data),
//   and lockstep_step() re-sending step k's states and proximities every
//   0.25 s until every arm's command for step k has come.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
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

class FakeArmSim {
 public:
  enum class Protocol { kLegacy, kLockstep };

  static constexpr double kHorizonM = 0.25;  // the scan horizon the proximities report
  static constexpr std::int64_t kDtNs = 20'000'000;

  explicit FakeArmSim(int domain, Protocol protocol = Protocol::kLegacy)
      : protocol_(protocol),
        participant_({.domain_id = domain, .name = "arm-conform-sim"}),
        clock_(participant_, dds::topics::kClock),
        description_(participant_, dds::topics::kRobotDescription),
        target_(participant_, dds::topics::kArmTarget),
        state_(participant_, dds::topics::kArmState),
        proximity_(participant_, dds::topics::kLinkProximity),
        cmd_(participant_, dds::topics::kJointCommand,
             [this](const msg::JointCommand& c, const dds::SampleMeta&) {
               std::lock_guard lock(m_);
               commands_[{c.arm_id().to_string(), c.step()}].push_back(c);
               all_commands_[c.arm_id().to_string()].push_back(c);
               cv_.notify_all();
             },
             {.depth = 1000}),
        status_(participant_, dds::topics::kArmStatus,
                [this](const msg::ArmStatus& s, const dds::SampleMeta&) {
                  std::lock_guard lock(m_);
                  statuses_[{s.arm_id().to_string(), s.step()}].push_back(s);
                  all_statuses_[s.arm_id().to_string()].push_back(s);
                  cv_.notify_all();
                },
                {.depth = 1000}),
        safety_(participant_, dds::topics::kSafetyEvent,
                [this](const msg::SafetyEvent& e, const dds::SampleMeta&) {
                  std::lock_guard lock(m_);
                  safety_events_.push_back(e);
                  cv_.notify_all();
                }),
        heartbeat_(participant_, dds::topics::kHeartbeat,
                   [this](const msg::Heartbeat& h, const dds::SampleMeta&) {
                     std::lock_guard lock(m_);
                     heartbeats_.insert(h.name().to_string());
                   }) {}

  bool lockstep() const { return protocol_ == Protocol::kLockstep; }

  // The controller reads state, proximity, target, description and clock
  // and writes commands, statuses and safety events: every one matched.
  bool wait_matched(std::chrono::milliseconds timeout) {
    return state_.wait_for_matched(1, timeout) && proximity_.wait_for_matched(1, timeout) &&
           target_.wait_for_matched(1, timeout) && description_.wait_for_matched(1, timeout) &&
           clock_.wait_for_matched(1, timeout) && cmd_.wait_for_matched(1, timeout) &&
           status_.wait_for_matched(1, timeout) && safety_.wait_for_matched(1, timeout);
  }

  // Which of the contract's endpoints are matched, and which saw an
  // incompatible QoS offer or request: "fzm/arm/state: matched" lines.
  std::string endpoint_report() const {
    std::ostringstream out;
    const auto line = [&out](std::string_view topic, std::size_t matched, std::uint64_t incompatible) {
      out << topic << ": " << (matched > 0 ? "matched" : "NOT matched");
      if (incompatible > 0) out << ", incompatible QoS seen " << incompatible << " time(s)";
      out << "\n";
    };
    line(dds::topics::kArmState.spec.name, state_.events().matched, state_.events().incompatible_qos);
    line(dds::topics::kLinkProximity.spec.name, proximity_.events().matched,
         proximity_.events().incompatible_qos);
    line(dds::topics::kArmTarget.spec.name, target_.events().matched, target_.events().incompatible_qos);
    line(dds::topics::kRobotDescription.spec.name, description_.events().matched,
         description_.events().incompatible_qos);
    line(dds::topics::kClock.spec.name, clock_.events().matched, clock_.events().incompatible_qos);
    line(dds::topics::kJointCommand.spec.name, cmd_.events().matched, cmd_.events().incompatible_qos);
    line(dds::topics::kArmStatus.spec.name, status_.events().matched, status_.events().incompatible_qos);
    line(dds::topics::kSafetyEvent.spec.name, safety_.events().matched, safety_.events().incompatible_qos);
    return out.str();
  }

  // Clock{k}; in lockstep with the manifest: this simulator's stamps up to
  // step k's data (stamp the states first: state_origin()).
  void clock(std::uint64_t step, bool running = true) {
    msg::Clock c;
    c.step(step);
    c.sim_time_ns(static_cast<std::int64_t>(step) * kDtNs);
    c.dt_s(static_cast<double>(kDtNs) * 1e-9);
    c.mode(msg::CLOCK_MODE_LOCKSTEP);
    c.running(running);
    if (lockstep()) c.manifest(dds::to_msg(ledger_.marks()));
    clock_.write(c);
  }

  // Lockstep: stamps the target (step 0, as fzm-sim stamps a scenario's
  // targets) without writing it, so a clock can name it before it is sent.
  msg::ArmTarget make_target(const std::string& arm, std::uint32_t id, std::vector<double> q,
                             double tol = 0.02) {
    msg::ArmTarget t;
    t.arm_id(arm);
    t.target_id(id);
    t.joint_target_rad(std::move(q));
    t.tolerance_rad(tol);
    if (lockstep()) t.origin(dds::to_msg(ledger_.stamp(dds::topics::kArmTarget.spec.name, arm, 0)));
    return t;
  }
  void write_target(const msg::ArmTarget& t) { target_.write(t); }
  void target(const std::string& arm, std::uint32_t id, std::vector<double> q, double tol = 0.02) {
    write_target(make_target(arm, id, std::move(q), tol));
  }

  // An arm's description with these joint limits (the rest: a 3-link arm of
  // 0.3 m links), as fzm-sim sends one per arm at start-up.
  void description(const std::string& arm, std::vector<double> min_rad, std::vector<double> max_rad) {
    msg::RobotDescription d;
    d.kind(msg::ROBOT_ARM);
    d.id(arm);
    const std::size_t n = min_rad.size();
    d.arm().link_length_m(std::vector<double>(n, 0.3));
    d.arm().link_radius_m(0.03);
    d.arm().link_z_m(0.5);
    d.arm().joint_min_rad(std::move(min_rad));
    d.arm().joint_max_rad(std::move(max_rad));
    d.arm().max_joint_speed_radps(std::vector<double>(n, 1.0));
    d.arm().motor_time_constant_s(0.05);
    d.arm().scan_horizon_m(kHorizonM);
    description_.write(d);
  }

  static std::int64_t stamp_of(std::uint64_t step) { return static_cast<std::int64_t>(step) * kDtNs + 7; }

  void state(const std::string& arm, std::uint64_t step, std::vector<double> q) {
    msg::ArmState s;
    s.arm_id(arm);
    s.step(step);
    s.stamp_ns(stamp_of(step));
    s.joint_velocity_radps(std::vector<double>(q.size(), 0.0));
    s.joint_position_rad(std::move(q));
    if (lockstep()) s.origin(dds::to_msg(state_origin(arm, step)));
    state_.write(s);
  }

  // Lockstep: the origin of `arm`'s state for step k, stamped once per step
  // (a re-send keeps its seq).
  lockstep::Origin state_origin(const std::string& arm, std::uint64_t k) {
    const auto it = state_origins_.find(arm);
    if (it != state_origins_.end() && it->second.step == k) return it->second;
    return state_origins_[arm] = ledger_.stamp(dds::topics::kArmState.spec.name, arm, k);
  }

  void proximity(const std::string& arm, std::uint64_t step, std::vector<msg::LinkDistance> links) {
    msg::LinkProximity p;
    p.arm_id(arm);
    p.step(step);
    p.stamp_ns(stamp_of(step));
    p.horizon_m(kHorizonM);
    p.links(std::move(links));
    proximity_.write(p);
  }

  // `n` links with nothing in their scan areas.
  static std::vector<msg::LinkDistance> clear(std::size_t n) {
    std::vector<msg::LinkDistance> v(n);
    for (auto& d : v) {
      d.left_detected(false);
      d.left_m(-kHorizonM);
      d.right_detected(false);
      d.right_m(kHorizonM);
    }
    return v;
  }

  struct ArmInput {
    std::string id;
    std::vector<double> q;
    std::vector<msg::LinkDistance> links;  // empty: clear, one per joint
  };

  // Both halves of step k of an arm, the proximity first if asked.
  void step(const ArmInput& a, std::uint64_t k, bool proximity_first = false) {
    const auto links = a.links.empty() ? clear(a.q.size()) : a.links;
    if (proximity_first) proximity(a.id, k, links);
    state(a.id, k, a.q);
    if (!proximity_first) proximity(a.id, k, links);
  }

  // Lockstep: plays step k as fzm-sim does: stamps every arm's state, writes
  // Clock{k} with its manifest, the states and proximities (one left out
  // with `drop_first_proximity` stands for a sample lost to a one-sided
  // match), then re-sends them every 0.25 s until every arm's command for
  // step k is in, at most `timeout`. True when the step was answered.
  bool lockstep_step(std::uint64_t k, const std::vector<ArmInput>& arms, std::chrono::milliseconds timeout,
                     bool drop_first_proximity = false, int* resends = nullptr) {
    for (const auto& a : arms) state_origin(a.id, k);
    clock(k);
    const auto send = [&](bool with_proximity) {
      for (const auto& a : arms) {
        state(a.id, k, a.q);
        if (with_proximity) proximity(a.id, k, a.links.empty() ? clear(a.q.size()) : a.links);
      }
    };
    send(!drop_first_proximity);
    const auto answered = [&] {
      for (const auto& a : arms)
        if (commands_.count({a.id, k}) == 0) return false;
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

  // The first command (status) answering step k of `arm`, waiting up to `timeout`.
  std::optional<msg::JointCommand> command(const std::string& arm, std::uint64_t k,
                                           std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    const auto key = std::make_pair(arm, k);
    if (!cv_.wait_for(lock, timeout, [&] { return commands_.count(key) > 0; })) return std::nullopt;
    return commands_[key].front();
  }
  std::optional<msg::ArmStatus> status(const std::string& arm, std::uint64_t k,
                                       std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    const auto key = std::make_pair(arm, k);
    if (!cv_.wait_for(lock, timeout, [&] { return statuses_.count(key) > 0; })) return std::nullopt;
    return statuses_[key].front();
  }

  std::vector<msg::JointCommand> commands_at(const std::string& arm, std::uint64_t k) {
    std::lock_guard lock(m_);
    const auto it = commands_.find({arm, k});
    return it == commands_.end() ? std::vector<msg::JointCommand>{} : it->second;
  }
  std::vector<msg::ArmStatus> statuses_at(const std::string& arm, std::uint64_t k) {
    std::lock_guard lock(m_);
    const auto it = statuses_.find({arm, k});
    return it == statuses_.end() ? std::vector<msg::ArmStatus>{} : it->second;
  }
  // Every command (status) of `arm` so far, in the order received.
  std::vector<msg::JointCommand> commands_of(const std::string& arm) {
    std::lock_guard lock(m_);
    const auto it = all_commands_.find(arm);
    return it == all_commands_.end() ? std::vector<msg::JointCommand>{} : it->second;
  }
  std::vector<msg::ArmStatus> statuses_of(const std::string& arm) {
    std::lock_guard lock(m_);
    const auto it = all_statuses_.find(arm);
    return it == all_statuses_.end() ? std::vector<msg::ArmStatus>{} : it->second;
  }

  std::vector<msg::SafetyEvent> safety_events() {
    std::lock_guard lock(m_);
    return safety_events_;
  }

  // The names in the heartbeats heard so far.
  std::set<std::string> heartbeat_names() {
    std::lock_guard lock(m_);
    return heartbeats_;
  }

 private:
  Protocol protocol_;
  lockstep::OutputLedger ledger_{std::string(lockstep::kSimulator)};
  std::map<std::string, lockstep::Origin> state_origins_;
  dds::Participant participant_;
  dds::Writer<msg::Clock> clock_;
  dds::Writer<msg::RobotDescription> description_;
  dds::Writer<msg::ArmTarget> target_;
  dds::Writer<msg::ArmState> state_;
  dds::Writer<msg::LinkProximity> proximity_;
  std::mutex m_;
  std::condition_variable cv_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::JointCommand>> commands_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::ArmStatus>> statuses_;
  std::map<std::string, std::vector<msg::JointCommand>> all_commands_;
  std::map<std::string, std::vector<msg::ArmStatus>> all_statuses_;
  std::vector<msg::SafetyEvent> safety_events_;
  std::set<std::string> heartbeats_;
  dds::Reader<msg::JointCommand> cmd_;
  dds::Reader<msg::ArmStatus> status_;
  dds::Reader<msg::SafetyEvent> safety_;
  dds::Reader<msg::Heartbeat> heartbeat_;
};

}  // namespace fzm::conform
