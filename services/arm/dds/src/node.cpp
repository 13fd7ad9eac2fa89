#include "fzm/arm/node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "fzm/dds/lockstep_msg.hpp"

namespace fzm::arm {

LinkSense to_sense(const msg::LinkDistance& d) {
  return LinkSense{d.left_detected(), d.left_m(), d.right_detected(), d.right_m()};
}

Target to_target(const msg::ArmTarget& t) {
  return Target{t.target_id(), t.joint_target_rad(), t.tolerance_rad()};
}

msg::ArmMotionState to_msg(MotionState state) {
  switch (state) {
    case MotionState::kIdle:
      return msg::ARM_IDLE;
    case MotionState::kMoving:
      return msg::ARM_MOVING;
    case MotionState::kArrived:
      return msg::ARM_ARRIVED;
    case MotionState::kStuck:
      return msg::ARM_STUCK;
    case MotionState::kStopped:
      return msg::ARM_STOPPED;
  }
  return msg::ARM_STOPPED;
}

namespace {
template <class D>
std::chrono::steady_clock::duration seconds(D s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}
dds::GuidPrefix prefix_of(const dds::SampleMeta& meta) {
  dds::GuidPrefix p{};
  std::copy_n(meta.writer_guid.begin(), p.size(), p.begin());
  return p;
}
}  // namespace

ArmNode::ArmNode(dds::Participant& participant, const ArmFactory& factory, NodeOptions options,
                 app::ShutdownSignal* shutdown)
    : factory_(factory),
      options_(std::move(options)),
      shutdown_(shutdown),
      deadline_(std::chrono::duration_cast<std::chrono::nanoseconds>(
          std::chrono::duration<double>(factory.params().input_deadline_s))),
      sim_watch_(seconds(options_.peer_timeout_s), seconds(options_.peer_exit_after_s)),
      command_writer_(participant, dds::topics::kJointCommand),
      status_writer_(participant, dds::topics::kArmStatus),
      safety_writer_(participant, dds::topics::kSafetyEvent) {
  thread_ = std::thread([this] { worker(); });
  // Readers last: their callbacks may run as soon as they exist.
  state_reader_ = std::make_unique<dds::Reader<msg::ArmState>>(
      participant, dds::topics::kArmState, [this](const msg::ArmState& s, const dds::SampleMeta& m) {
        guarded([&] {
          const std::string id = s.arm_id().to_string();
          if (!wanted(id)) return;
          std::lock_guard lock(mutex_);
          heard_sim_locked(m);
          Inbox& in = inbox_[id];
          in.state = s;
          if (s.origin().writer().size() != 0) protocol_ = true;
          ++in.seq;
          in.last_input = Clock::now();
          dirty_ = true;
          cv_.notify_one();
        });
      });
  proximity_reader_ = std::make_unique<dds::Reader<msg::LinkProximity>>(
      participant, dds::topics::kLinkProximity,
      [this](const msg::LinkProximity& p, const dds::SampleMeta& m) {
        guarded([&] {
          const std::string id = p.arm_id().to_string();
          if (!wanted(id)) return;
          std::lock_guard lock(mutex_);
          heard_sim_locked(m);
          Inbox& in = inbox_[id];
          in.proximity = p;
          ++in.seq;
          in.last_input = Clock::now();
          dirty_ = true;
          cv_.notify_one();
        });
      });
  target_reader_ = std::make_unique<dds::Reader<msg::ArmTarget>>(
      participant, dds::topics::kArmTarget, [this](const msg::ArmTarget& t, const dds::SampleMeta&) {
        guarded([&] {
          const std::string id = t.arm_id().to_string();
          if (!wanted(id)) return;
          std::lock_guard lock(mutex_);
          Inbox& in = inbox_[id];
          in.target = t;
          in.target_changed = true;
          in.target_seq = std::max(in.target_seq, t.origin().seq());
          dirty_ = true;
          cv_.notify_one();
        });
      });
  description_reader_ = std::make_unique<dds::Reader<msg::RobotDescription>>(
      participant, dds::topics::kRobotDescription,
      [this](const msg::RobotDescription& d, const dds::SampleMeta&) {
        guarded([&] {
          const std::string id = d.id().to_string();
          if (d.kind() != msg::ROBOT_ARM || !wanted(id)) return;
          std::lock_guard lock(mutex_);
          Inbox& in = inbox_[id];
          in.description = d.arm();
          in.description_changed = true;
          dirty_ = true;
          cv_.notify_one();
        });
      });
  clock_reader_ = std::make_unique<dds::Reader<msg::Clock>>(
      participant, dds::topics::kClock, [this](const msg::Clock& c, const dds::SampleMeta& m) {
        guarded([&] {
          {
            std::lock_guard lock(mutex_);
            heard_sim_locked(m);
            clock_step_ = c.step();
            manifest_ = dds::manifest_of(c);
            dirty_ = true;
            cv_.notify_one();
          }
          if (!c.running() && options_.exit_on_clock_end && shutdown_) {
            spdlog::info("the clock stopped at step {}: exiting", c.step());
            shutdown_->request();
          }
        });
      });
  heartbeat_reader_ = std::make_unique<dds::Reader<msg::Heartbeat>>(
      participant, dds::topics::kHeartbeat, [this](const msg::Heartbeat&, const dds::SampleMeta& m) {
        guarded([&] {
          // The simulator's heartbeat (its own 2 Hz thread): alive even
          // while a lockstep step waits for someone else.
          // Only under a lockstep clock (see fzm-navigator): in real time a
          // simulator that does not step is lost, even if its process beats.
          std::lock_guard lock(mutex_);
          if (manifest_.active() && sim_participant_ && prefix_of(m) == *sim_participant_)
            heard_sim_locked(m);
        });
      });
}

void ArmNode::heard_sim_locked(const dds::SampleMeta& meta) {
  sim_participant_ = prefix_of(meta);
  if (sim_watch_.heard(Clock::now()) == app::PeerWatch::Change::kBack) {
    sim_back_ = true;
    dirty_ = true;
    cv_.notify_one();
  }
}

void ArmNode::publish_safety(const std::string& arm_id, const Arm& arm, msg::SafetyEventKind kind,
                             const std::string& reason, double since_s) {
  msg::SafetyEvent e;
  e.source("fzm-arm");
  e.subject("arm/" + arm_id);
  e.kind(kind);
  if (arm.last_state) {
    e.step(arm.last_state->step());
    e.stamp_ns(arm.last_state->stamp_ns());
    double speed = 0.0;
    for (double w : arm.last_state->joint_velocity_radps()) speed = std::max(speed, std::abs(w));
    e.speed(speed);
  }
  e.wall_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(
                std::chrono::system_clock::now().time_since_epoch())
                .count());
  e.since_s(since_s);
  e.reason(reason.substr(0, 256));
  safety_writer_.write(e);
}

void ArmNode::on_peer_change(app::PeerWatch::Change change, double silent_s, bool lockstep) {
  using Change = app::PeerWatch::Change;
  if (change == Change::kBack) {
    spdlog::info("fzm-sim is back: resuming");
    for (const auto& [id, arm] : arms_)
      publish_safety(id, arm, msg::SAFETY_PEER_RESUMED, "fzm-sim heard again", 0.0);
  } else if (change == Change::kLost) {
    counters_.peer_lost.fetch_add(1);
    char reason[160];
    std::snprintf(reason, sizeof reason,
                  "fzm-sim silent for %.2f s (no clock, state, proximity or heartbeat)", silent_s);
    spdlog::warn("{}: every arm STOPPED", reason);
    for (auto& [id, arm] : arms_) {
      const std::uint64_t step = arm.answered.value_or(0);
      const StepOutput stop = arm.session.stopped(step);
      if (!lockstep) {
        publish(id, stop, 0, arm.joints ? arm.joints : arm.session.links());
      } else {
        // Lockstep: the status only, no command that could answer a step.
        msg::ArmStatus st;
        st.arm_id(id);
        st.step(step);
        st.stamp_ns(arm.last_stamp_ns);
        st.target_id(stop.target_id);
        st.state(msg::ARM_STOPPED);
        st.distance_to_target_rad(stop.distance_rad);
        status_writer_.write(st);
      }
      publish_safety(id, arm, msg::SAFETY_PEER_SILENT, reason, silent_s);
    }
  } else if (change == Change::kGiveUp && options_.exit_on_clock_end && shutdown_) {
    spdlog::error("fzm-sim silent for {:.2f} s: exiting (status {})", silent_s, app::kExitPeerLost);
    exit_code_.store(app::kExitPeerLost);
    shutdown_->request();
  }
}

ArmNode::~ArmNode() {
  // No callback runs once the readers are gone; then the worker may stop.
  heartbeat_reader_.reset();
  clock_reader_.reset();
  description_reader_.reset();
  target_reader_.reset();
  proximity_reader_.reset();
  state_reader_.reset();
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_one();
  if (thread_.joinable()) thread_.join();
}

bool ArmNode::wanted(const std::string& arm_id) const {
  return options_.arms.empty() || options_.arms.count(arm_id) != 0;
}

template <class F>
void ArmNode::guarded(F&& f) noexcept {
  try {
    f();
  } catch (...) {
    // Never into the middleware: count it, the worker carries on.
    counters_.callback_failures.fetch_add(1);
  }
}

void ArmNode::worker() {
  const auto poll = std::clamp(std::chrono::duration_cast<std::chrono::milliseconds>(deadline_ / 4),
                               std::chrono::milliseconds(5), std::chrono::milliseconds(100));
  std::map<std::string, Inbox> snapshot;
  std::optional<std::uint64_t> clock_step;
  lockstep::Manifest manifest;
  bool protocol = false;
  std::vector<std::pair<app::PeerWatch::Change, double>> peer;
  for (;;) {
    peer.clear();
    {
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, poll, [&] { return stop_ || dirty_; });
      if (stop_) return;
      dirty_ = false;
      const auto at = Clock::now();
      if (std::exchange(sim_back_, false)) peer.emplace_back(app::PeerWatch::Change::kBack, 0.0);
      if (const auto c = sim_watch_.poll(at); c != app::PeerWatch::Change::kNone)
        peer.emplace_back(c, sim_watch_.silent_s(at));
      // Copy what is new; targets are consumed so each is applied once.
      snapshot.clear();
      for (auto& [id, in] : inbox_) {
        snapshot[id] = in;
        in.target_changed = false;
        in.description_changed = false;
      }
      clock_step = clock_step_;
      manifest = manifest_;
      protocol = protocol_;
    }
    const auto now = Clock::now();
    for (const auto& [change, silent_s] : peer) on_peer_change(change, silent_s, manifest.active());
    for (const auto& [id, in] : snapshot) {
      try {
        auto it = arms_.find(id);
        if (it == arms_.end()) {
          it = arms_.emplace(id, Arm(factory_.make_session())).first;
          spdlog::info("arm '{}': serving ({} links)", id, it->second.session.links());
        }
        serve(id, it->second, in, clock_step, manifest);
        if (!protocol) check_deadline(id, it->second, now);
      } catch (const std::exception& e) {
        counters_.errors.fetch_add(1);
        spdlog::error("arm '{}': {}", id, e.what());
      }
    }
  }
}

void ArmNode::serve(const std::string& arm_id, Arm& arm, const Inbox& in,
                    std::optional<std::uint64_t> clock_step, const lockstep::Manifest& manifest) {
  if (in.description_changed && in.description) {
    // Before the target: a target that came with the description is checked
    // against its limits.
    if (const auto error =
            arm.session.set_joint_limits(in.description->joint_min_rad(), in.description->joint_max_rad())) {
      spdlog::error("arm '{}': its description does not fit: {}", arm_id, *error);
    } else {
      spdlog::info("arm '{}': joint limits from its description", arm_id);
    }
  }
  if (in.target_changed && in.target) {
    if (const auto error = arm.session.set_target(to_target(*in.target))) {
      spdlog::error("arm '{}': {}", arm_id, *error);
    } else {
      spdlog::info("arm '{}': target {} (tolerance {:.4f} rad)", arm_id, in.target->target_id(),
                   in.target->tolerance_rad());
    }
  }
  if (in.state && in.state->origin().writer().size() != 0 &&
      !(arm.answered && *arm.answered >= in.state->step())) {
    // A lockstep simulator: step k is answered with step k's clock in and
    // the target its manifest names (it was written before step 0's state,
    // by another writer, so DDS may deliver it after).
    if (!clock_step || *clock_step < in.state->step()) return;
    const auto want = manifest.seq(lockstep::kSimulator, dds::topics::kArmTarget.spec.name, arm_id);
    if (*clock_step == in.state->step() && want && in.target_seq < *want) return;
  }
  arm.last_input = std::max(arm.last_input, in.last_input);
  if (!in.state || !in.proximity) return;
  const msg::ArmState& s = *in.state;
  const msg::LinkProximity& p = *in.proximity;
  if (s.step() != p.step()) return;  // the other half of this step is on its way
  arm.last_state = s;
  const bool fresh = in.seq != arm.seen_seq;
  arm.seen_seq = in.seq;
  if (arm.answered && *arm.answered >= s.step()) {
    // The simulator sends a step again when an answer is missing (a late
    // match can lose it): repeat the same answer, without stepping the
    // monitor twice.
    // After a silence this also replaces the zero command sent meanwhile.
    if (fresh && *arm.answered == s.step()) {
      publish(arm_id, arm.last_output, arm.last_stamp_ns, arm.joints);
      arm.silent = false;
    }
    return;
  }

  std::vector<LinkSense> senses;
  senses.reserve(p.links().size());
  for (const auto& d : p.links()) senses.push_back(to_sense(d));
  arm.joints = s.joint_position_rad().size();
  StepOutput out = arm.session.step(
      StepInput{s.step(), s.stamp_ns(), std::span<const double>(s.joint_position_rad()), senses});
  if (!out.error.empty()) {
    counters_.errors.fetch_add(1);
    if (!arm.error_logged) spdlog::error("arm '{}': step {}: {}", arm_id, s.step(), out.error);
    arm.error_logged = true;
  }
  if (arm.silent) spdlog::info("arm '{}': inputs back at step {}", arm_id, s.step());
  arm.silent = false;
  arm.answered = s.step();
  publish(arm_id, out, s.stamp_ns(), arm.joints);
  arm.last_output = std::move(out);
  arm.last_stamp_ns = s.stamp_ns();
  counters_.steps.fetch_add(1);
}

void ArmNode::check_deadline(const std::string& arm_id, Arm& arm, Clock::time_point now) {
  if (arm.last_input == Clock::time_point{} || now - arm.last_input < deadline_) return;
  if (arm.silent && now - arm.last_stopped < deadline_) return;
  if (!arm.silent)
    spdlog::warn("arm '{}': no state or proximity for {:.2f} s: zero motion", arm_id,
                 std::chrono::duration<double>(now - arm.last_input).count());
  arm.silent = true;
  arm.last_stopped = now;
  // Stamped with the last step answered: a late duplicate for a step the
  // simulator has already passed is ignored there; the zero motion holds
  // until the inputs come back.
  const std::uint64_t step = arm.answered.value_or(0);
  publish(arm_id, arm.session.stopped(step), 0, arm.joints ? arm.joints : arm.session.links());
  counters_.stopped.fetch_add(1);
}

void ArmNode::publish(const std::string& arm_id, const StepOutput& out, std::int64_t stamp_ns,
                      std::size_t joints) {
  msg::JointCommand cmd;
  cmd.arm_id(arm_id);
  cmd.step(out.step);
  cmd.stamp_ns(stamp_ns);
  std::vector<double> tau = out.tau;
  tau.resize(std::min<std::size_t>(joints, 8), 0.0);  // an arm that does not fit gets zeros of its own size
  cmd.motor_command(tau);
  cmd.valid_for_s(factory_.params().command_validity_s);
  if (!command_writer_.write(cmd))
    spdlog::warn("arm '{}': joint command for step {} refused", arm_id, out.step);

  msg::ArmStatus st;
  st.arm_id(arm_id);
  st.step(out.step);
  st.stamp_ns(stamp_ns);
  st.target_id(out.target_id);
  st.state(to_msg(out.state));
  st.distance_to_target_rad(out.distance_rad);
  status_writer_.write(st);
}

}  // namespace fzm::arm
