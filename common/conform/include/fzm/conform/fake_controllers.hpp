#pragma once
// The controllers' side of the simulator's contract, played by the
// conformance kit (fzm conform simulator, tests/sim/test_sim_node.cpp): a
// test-double navigator for each robot, an arm controller for each arm
// (JointCommand{k}: τ = `tau` on joint 1, 0 on the others, once it holds
// Clock{k}, ArmState{k} and LinkProximity{k}), and optionally a lockstep
// participant that acknowledges each step (docs/sim.md, "Lockstep
// protocol"). It answers every step k (repeats included) once it holds
// Clock{k}, MobileState{k} and RangeScan{k} of the robot, with a
// DriveCommand{step = k} (Δθ = 0, Δv = `delta_speed`), and, once every robot
// of step k is answered, a StepAck{participant, k} listing no outputs (a
// participant that writes nothing still acknowledges). It records what the
// simulator publishes, with the wall time it came. Step 0 waits until both
// ends of every topic it reads are matched (both_ends_matched_locked). Runs in the calling
// process over the project's factory, on the caller's own domain.
//
// Faults, for the clauses that check what the simulator does about them:
// `silent_from` (no command and no ack from that step on), `bad_at` (a NaN
// Δθ at that step), `hold_at` (step k's answer, or only its ack, withheld
// until release()).
#include <chrono>
#include <condition_variable>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fzm/dds/participant.hpp"
#include "fzm/dds/topics.hpp"

namespace fzm::conform {

class FakeControllers {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    std::vector<std::string> robots{"r1"};
    std::vector<std::string> arms;  // each answered with a JointCommand (τ of joint 1: `tau`)
    double tau = 0.0;
    std::string participant = "navigator";  // its --lockstep-name; empty: no StepAck
    double delta_speed = 0.0;               // every command's Δv (m/s)
    std::optional<std::uint64_t> silent_from;
    std::optional<std::uint64_t> bad_at;
    std::optional<std::uint64_t> hold_at;  // withheld until release()
    bool hold_only_ack = false;            // hold_at withholds the ack, not the commands
    bool controller = true;                // false: no command writer at all (nobody to step)
  };

  struct ClockSeen {
    msg::Clock clock;
    Clock::time_point at;
  };
  struct StateSeen {
    msg::MobileState state;
    Clock::time_point at;
  };

  FakeControllers(int domain, Options options)
      : options_(std::move(options)),
        participant_({.domain_id = domain, .name = "sim-test-controllers"}),
        drive_(options_.controller ? std::make_unique<dds::Writer<msg::DriveCommand>>(
                                         participant_, dds::topics::kDriveCommand)
                                   : nullptr),
        joint_(
            options_.controller && !options_.arms.empty()
                ? std::make_unique<dds::Writer<msg::JointCommand>>(participant_, dds::topics::kJointCommand)
                : nullptr),
        world_command_(participant_, dds::topics::kWorldCommand),
        ack_(participant_, dds::topics::kStepAck),
        clock_(participant_, dds::topics::kClock,
               [this](const msg::Clock& c, const dds::SampleMeta&) {
                 {
                   std::lock_guard lock(m_);
                   clocks_.push_back({c, Clock::now()});
                   cv_.notify_all();
                 }
                 for (const auto& r : options_.robots) answer(r, c.step());
                 for (const auto& a : options_.arms) answer_arm(a, c.step());
               },
               {.depth = 0}),
        state_(participant_, dds::topics::kMobileState,
               [this](const msg::MobileState& s, const dds::SampleMeta&) {
                 {
                   std::lock_guard lock(m_);
                   states_[{s.robot_id().to_string(), s.step()}].push_back({s, Clock::now()});
                   cv_.notify_all();
                 }
                 answer(s.robot_id().to_string(), s.step());
               },
               {.depth = 0}),
        scan_(participant_, dds::topics::kRangeScan,
              [this](const msg::RangeScan& s, const dds::SampleMeta&) {
                bool first = false;
                {
                  std::lock_guard lock(m_);
                  first = scans_[{s.robot_id().to_string(), s.step()}]++ == 0;
                  cv_.notify_all();
                }
                if (first) answer(s.robot_id().to_string(), s.step());
              },
              {.depth = 0}),
        arm_state_(participant_, dds::topics::kArmState,
                   [this](const msg::ArmState& s, const dds::SampleMeta&) {
                     {
                       std::lock_guard lock(m_);
                       arm_states_[{s.arm_id().to_string(), s.step()}].push_back(s);
                       cv_.notify_all();
                     }
                     answer_arm(s.arm_id().to_string(), s.step());
                   },
                   {.depth = 0}),
        proximity_(participant_, dds::topics::kLinkProximity,
                   [this](const msg::LinkProximity& p, const dds::SampleMeta&) {
                     bool first = false;
                     {
                       std::lock_guard lock(m_);
                       auto& v = proximities_[{p.arm_id().to_string(), p.step()}];
                       first = v.empty();
                       v.push_back(p);
                       cv_.notify_all();
                     }
                     if (first) answer_arm(p.arm_id().to_string(), p.step());
                   },
                   {.depth = 0}),
        goal_(participant_, dds::topics::kLocalGoal,
              [this](const msg::LocalGoal& g, const dds::SampleMeta&) {
                std::lock_guard lock(m_);
                goals_.push_back({g, Clock::now()});
                cv_.notify_all();
              }),
        description_(participant_, dds::topics::kRobotDescription,
                     [this](const msg::RobotDescription& d, const dds::SampleMeta&) {
                       std::lock_guard lock(m_);
                       descriptions_.push_back({d, Clock::now()});
                       cv_.notify_all();
                     }),
        collision_(participant_, dds::topics::kCollision,
                   [this](const msg::CollisionEvent& e, const dds::SampleMeta&) {
                     std::lock_guard lock(m_);
                     collisions_.push_back(e);
                     cv_.notify_all();
                   },
                   {.depth = 0}),
        safety_(participant_, dds::topics::kSafetyEvent,
                [this](const msg::SafetyEvent& e, const dds::SampleMeta&) {
                  std::lock_guard lock(m_);
                  safety_events_.push_back(e);
                  cv_.notify_all();
                },
                {.depth = 0}),
        world_(participant_, dds::topics::kWorld,
               [this](const msg::WorldObstacles& w, const dds::SampleMeta&) {
                 std::lock_guard lock(m_);
                 worlds_.push_back(w);
                 cv_.notify_all();
               }) {
    // Last, as fzm-logger does (docs/logger.md): a heartbeat heard shows its
    // writer had processed every other reader's announcement.
    heartbeat_ = std::make_unique<dds::Reader<msg::Heartbeat>>(
        participant_, dds::topics::kHeartbeat, [this](const msg::Heartbeat& h, const dds::SampleMeta&) {
          std::lock_guard lock(m_);
          heartbeats_.insert(h.name().to_string());
          cv_.notify_all();
        });
  }

  ~FakeControllers() {
    // No answer from a callback racing with the members' destruction.
    std::lock_guard lock(m_);
    closed_ = true;
  }

  // The simulator has matched what a controller reads (clock, state, scan)
  // and what it writes (the drive command, when there is a controller).
  bool wait_matched(std::chrono::milliseconds timeout) const {
    return clock_.wait_for_matched(1, timeout) && state_.wait_for_matched(1, timeout) &&
           scan_.wait_for_matched(1, timeout) && (!drive_ || drive_->wait_for_matched(1, timeout)) &&
           (options_.arms.empty() ||
            (arm_state_.wait_for_matched(1, timeout) && proximity_.wait_for_matched(1, timeout) &&
             (!joint_ || joint_->wait_for_matched(1, timeout))));
  }

  // Answers the held step (or its ack).
  void release() {
    std::optional<std::uint64_t> k;
    {
      std::lock_guard lock(m_);
      released_ = true;
      k = options_.hold_at;
    }
    if (k)
      for (const auto& r : options_.robots) answer(r, *k);
    for (const auto& a : options_.arms) answer_arm(a, *k);
  }

  // Polls nothing: waits on the samples' arrival for `pred` (called with the
  // lock held) for up to `timeout`.
  bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, pred);
  }

  // Accessors for use inside wait_until's predicate (the lock is held) or
  // after snapshot() (a copy).
  struct Seen {
    std::vector<ClockSeen> clocks;
    std::map<std::pair<std::string, std::uint64_t>, std::vector<StateSeen>> states;
    std::map<std::pair<std::string, std::uint64_t>, int> scans;
    std::map<std::pair<std::string, std::uint64_t>, Clock::time_point> answered;  // first command
    std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::ArmState>> arm_states;
    std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::LinkProximity>> proximities;
    std::map<std::pair<std::string, std::uint64_t>, Clock::time_point> arm_answered;  // first command
    std::map<std::uint64_t, Clock::time_point> acked;                                 // first ack
    std::vector<std::pair<msg::LocalGoal, Clock::time_point>> goals;
    std::vector<std::pair<msg::RobotDescription, Clock::time_point>> descriptions;
    std::vector<msg::CollisionEvent> collisions;
    std::vector<msg::SafetyEvent> safety_events;
    std::vector<msg::WorldObstacles> worlds;
    std::set<std::string> heartbeats;
  };
  Seen snapshot() {
    std::lock_guard lock(m_);
    return Seen{clocks_, states_, scans_,        answered_,   arm_states_,    proximities_, arm_answered_,
                acked_,  goals_,  descriptions_, collisions_, safety_events_, worlds_,      heartbeats_};
  }
  // Inside wait_until's predicate only.
  const std::vector<ClockSeen>& clocks_locked() const { return clocks_; }
  std::size_t states_locked(const std::string& robot, std::uint64_t k) const {
    const auto it = states_.find({robot, k});
    return it == states_.end() ? 0 : it->second.size();
  }
  std::size_t arm_states_locked(const std::string& arm, std::uint64_t k) const {
    const auto it = arm_states_.find({arm, k});
    return it == arm_states_.end() ? 0 : it->second.size();
  }
  bool answered_locked(const std::string& robot, std::uint64_t k) const {
    return answered_.count({robot, k}) > 0;
  }
  const std::vector<msg::CollisionEvent>& collisions_locked() const { return collisions_; }
  const std::vector<msg::SafetyEvent>& safety_events_locked() const { return safety_events_; }
  const std::vector<msg::WorldObstacles>& worlds_locked() const { return worlds_; }
  const std::set<std::string>& heartbeats_locked() const { return heartbeats_; }
  // A description and a goal have come (the latched topics).
  bool latched_locked() const { return !descriptions_.empty() && !goals_.empty(); }
  bool clock_seen_locked(std::uint64_t k) const {
    for (const auto& c : clocks_)
      if (c.clock.step() >= k) return true;
    return false;
  }

  void world_command(const msg::WorldCommand& c) { world_command_.write(c); }
  bool wait_world_command_matched(std::chrono::milliseconds timeout) const {
    return world_command_.wait_for_matched(1, timeout);
  }

  // For the evidence when nothing matched.
  std::string endpoint_report() const {
    std::string out;
    const auto line = [&out](const char* topic, std::size_t matched, std::uint64_t incompatible) {
      out += std::string(topic) + (matched > 0 ? ": matched" : ": NOT matched");
      if (incompatible > 0) out += ", incompatible QoS seen " + std::to_string(incompatible) + " time(s)";
      out += "; ";
    };
    line("fzm/sim/clock", clock_.events().matched, clock_.events().incompatible_qos);
    line("fzm/mobile/state", state_.events().matched, state_.events().incompatible_qos);
    line("fzm/mobile/scan", scan_.events().matched, scan_.events().incompatible_qos);
    if (drive_) line("fzm/mobile/drive_cmd", drive_->events().matched, drive_->events().incompatible_qos);
    return out;
  }

 private:
  // Answers robot's step k if Clock{k}, its state and its scan are in. A
  // state that comes again (the simulator's re-send) is answered again.
  void answer(const std::string& robot, std::uint64_t k) {
    if (!drive_) return;
    bool ack = false;
    msg::DriveCommand c;
    {
      std::lock_guard lock(m_);
      if (closed_) return;
      if (options_.silent_from && k >= *options_.silent_from) return;
      if (k == 0 && !both_ends_matched_locked()) return;  // the re-send brings step 0 again
      bool clocked = false;
      for (const auto& seen : clocks_) clocked = clocked || seen.clock.step() == k;
      const auto st = states_.find({robot, k});
      if (!clocked || st == states_.end() || scans_.count({robot, k}) == 0) return;
      const bool held = options_.hold_at == k && !released_;
      if (held && !options_.hold_only_ack) return;
      c.robot_id(robot);
      c.step(k);
      c.stamp_ns(st->second.back().state.stamp_ns());
      c.valid_for_s(0.5);
      c.delta_heading_rad(options_.bad_at == k ? std::numeric_limits<double>::quiet_NaN() : 0.0);
      c.delta_speed_mps(options_.delta_speed);
      answered_.emplace(std::make_pair(robot, k), Clock::now());
      ack = !held && all_answered_locked(k);
    }
    drive_->write(c);
    if (ack) acknowledge(k);
  }

  // The same for an arm: Clock{k}, its ArmState{k} and LinkProximity{k}.
  void answer_arm(const std::string& arm, std::uint64_t k) {
    if (!joint_) return;
    bool ack = false;
    msg::JointCommand c;
    {
      std::lock_guard lock(m_);
      if (closed_) return;
      if (options_.silent_from && k >= *options_.silent_from) return;
      if (k == 0 && !both_ends_matched_locked()) return;
      bool clocked = false;
      for (const auto& seen : clocks_) clocked = clocked || seen.clock.step() == k;
      const auto st = arm_states_.find({arm, k});
      if (!clocked || st == arm_states_.end() || proximities_.count({arm, k}) == 0) return;
      const bool held = options_.hold_at == k && !released_;
      if (held && !options_.hold_only_ack) return;
      std::vector<double> tau(st->second.back().joint_position_rad().size(), 0.0);
      if (!tau.empty()) tau[0] = options_.tau;
      c.arm_id(arm);
      c.step(k);
      c.stamp_ns(st->second.back().stamp_ns());
      c.valid_for_s(0.5);
      c.motor_command(tau);
      arm_answered_.emplace(std::make_pair(arm, k), Clock::now());
      ack = !held && all_answered_locked(k);
    }
    joint_->write(c);
    if (ack) acknowledge(k);
  }

  // Every robot and arm of step k answered, and a participant to ack it.
  bool all_answered_locked(std::uint64_t k) {
    if (options_.participant.empty()) return false;
    for (const auto& r : options_.robots)
      if (answered_.count({r, k}) == 0) return false;
    for (const auto& a : options_.arms)
      if (arm_answered_.count({a, k}) == 0) return false;
    acked_.emplace(k, Clock::now());
    return true;
  }

  void acknowledge(std::uint64_t k) {
    msg::StepAck a;
    a.participant(options_.participant);
    a.step(k);
    ack_.write(a);
  }

  // Step 0 is answered once every reader here has matched the simulator's
  // writer (this end) and a heartbeat has come from it: the heartbeat reader
  // is created last, so its writer had processed every other reader's
  // announcement and matched them (that end; docs/logger.md, "What `fzm
  // run --record` does now"). Without it a run of a few milliseconds could
  // end before a latched event reached this side.
  bool both_ends_matched_locked() const {
    return !heartbeats_.empty() && clock_.matched() > 0 && state_.matched() > 0 && scan_.matched() > 0 &&
           goal_.matched() > 0 && description_.matched() > 0 && collision_.matched() > 0 &&
           safety_.matched() > 0 && world_.matched() > 0 &&
           (options_.arms.empty() || (arm_state_.matched() > 0 && proximity_.matched() > 0));
  }

  Options options_;
  std::mutex m_;
  std::condition_variable cv_;
  bool closed_ = false;    // guarded by m_
  bool released_ = false;  // guarded by m_
  std::vector<ClockSeen> clocks_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<StateSeen>> states_;
  std::map<std::pair<std::string, std::uint64_t>, int> scans_;
  std::map<std::pair<std::string, std::uint64_t>, Clock::time_point> answered_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::ArmState>> arm_states_;
  std::map<std::pair<std::string, std::uint64_t>, std::vector<msg::LinkProximity>> proximities_;
  std::map<std::pair<std::string, std::uint64_t>, Clock::time_point> arm_answered_;
  std::map<std::uint64_t, Clock::time_point> acked_;
  std::vector<std::pair<msg::LocalGoal, Clock::time_point>> goals_;
  std::vector<std::pair<msg::RobotDescription, Clock::time_point>> descriptions_;
  std::vector<msg::CollisionEvent> collisions_;
  std::vector<msg::SafetyEvent> safety_events_;
  std::vector<msg::WorldObstacles> worlds_;
  std::set<std::string> heartbeats_;
  dds::Participant participant_;
  // Writers before the readers whose callbacks use them.
  std::unique_ptr<dds::Writer<msg::DriveCommand>> drive_;
  std::unique_ptr<dds::Writer<msg::JointCommand>> joint_;
  dds::Writer<msg::WorldCommand> world_command_;
  dds::Writer<msg::StepAck> ack_;
  dds::Reader<msg::Clock> clock_;
  dds::Reader<msg::MobileState> state_;
  dds::Reader<msg::RangeScan> scan_;
  dds::Reader<msg::ArmState> arm_state_;
  dds::Reader<msg::LinkProximity> proximity_;
  dds::Reader<msg::LocalGoal> goal_;
  dds::Reader<msg::RobotDescription> description_;
  dds::Reader<msg::CollisionEvent> collision_;
  dds::Reader<msg::SafetyEvent> safety_;
  dds::Reader<msg::WorldObstacles> world_;
  std::unique_ptr<dds::Reader<msg::Heartbeat>> heartbeat_;
};

}  // namespace fzm::conform
