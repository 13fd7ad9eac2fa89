#pragma once
/// @file
/// The fzm-arm DDS node: many arms in one process through the keyed arm
/// topics (docs/arm.md has the contract table).
///
///   in : fzm/arm/state (ArmState), fzm/arm/proximity (LinkProximity),
///        fzm/arm/target (ArmTarget, latched)
///   out: fzm/arm/joint_cmd (JointCommand, step == the state's step),
///        fzm/arm/status (ArmStatus)
///
/// A step of an arm is answered once both its ArmState and its
/// LinkProximity for that step have arrived (lockstep). Reader callbacks only
/// copy samples into a guarded inbox; one worker thread runs the sessions and
/// writes, so no exception can reach the middleware's threads.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "fzm/app/peer_watch.hpp"
#include "fzm/app/shutdown.hpp"
#include "fzm/arm/session.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/lockstep/lockstep.hpp"

namespace fzm::arm {

struct NodeOptions {
  /// Arms to serve; empty: every arm that publishes a state.
  std::set<std::string> arms;
  /// Ask for shutdown when fzm/sim/clock says running = false, or (status
  /// app::kExitPeerLost) after peer_exit_after_s of fzm-sim's silence.
  bool exit_on_clock_end = false;
  /// Peer loss (docs/arm.md, "Peer loss"): wall-clock seconds without
  /// anything from fzm-sim (clock, state, proximity, its heartbeat) before
  /// every arm is reported ARM_STOPPED with the reason on fzm/system/safety_event.
  double peer_timeout_s = 1.5;
  double peer_exit_after_s = 5.0;
};

/// Counters, written by the worker and read anywhere.
struct NodeCounters {
  std::atomic<std::uint64_t> steps{0};    ///< commands answering a step
  std::atomic<std::uint64_t> stopped{0};  ///< zero commands sent because inputs were late
  std::atomic<std::uint64_t> errors{0};   ///< steps whose inputs did not fit the arm
  std::atomic<std::uint64_t> callback_failures{0};
  std::atomic<std::uint64_t> peer_lost{0};  ///< times fzm-sim was reported lost
};

class ArmNode {
 public:
  /// `shutdown` is asked to stop under NodeOptions::exit_on_clock_end.
  ArmNode(dds::Participant& participant, const ArmFactory& factory, NodeOptions options = {},
          app::ShutdownSignal* shutdown = nullptr);
  ~ArmNode();
  ArmNode(const ArmNode&) = delete;
  ArmNode& operator=(const ArmNode&) = delete;

  const NodeCounters& counters() const noexcept { return counters_; }
  /// 0, or app::kExitPeerLost once it gave up on a silent simulator.
  int exit_code() const noexcept { return exit_code_.load(); }

 private:
  using Clock = std::chrono::steady_clock;
  // Guarded by mutex_: the newest samples of one arm, as the readers got them.
  struct Inbox {
    std::optional<msg::ArmState> state;
    std::optional<msg::LinkProximity> proximity;
    std::optional<msg::ArmTarget> target;
    bool target_changed = false;
    std::uint64_t target_seq = 0;                    // the newest target's origin seq
    std::optional<msg::ArmDescription> description;  // fzm/sim/robot_description
    bool description_changed = false;
    std::uint64_t seq = 0;  // bumped by every state or proximity sample
    Clock::time_point last_input{};
  };
  // Worker thread only.
  struct Arm {
    explicit Arm(ArmSession s) : session(std::move(s)) {}
    ArmSession session;
    std::optional<std::uint64_t> answered;  // last step answered
    std::uint64_t seen_seq = 0;             // inbox seq last looked at
    StepOutput last_output;                 // the answer to `answered`
    std::int64_t last_stamp_ns = 0;
    std::optional<msg::ArmState> last_state;  // the newest state served (for the safety events)
    Clock::time_point last_input{};
    Clock::time_point last_stopped{};
    bool silent = false;
    bool error_logged = false;
    std::size_t joints = 0;  // as the arm last reported
  };

  bool wanted(const std::string& arm_id) const;
  template <class F>
  void guarded(F&& f) noexcept;
  void worker();
  // `clock_step` and `manifest`: the worker's copy of the newest clock's.
  void serve(const std::string& arm_id, Arm& arm, const Inbox& in, std::optional<std::uint64_t> clock_step,
             const lockstep::Manifest& manifest);
  void check_deadline(const std::string& arm_id, Arm& arm, Clock::time_point now);
  void publish(const std::string& arm_id, const StepOutput& out, std::int64_t stamp_ns, std::size_t joints);
  // Under mutex_: something from fzm-sim (the writer's participant is the simulator's).
  void heard_sim_locked(const dds::SampleMeta& meta);
  // Worker: the peer watch's verdict, acted on for every arm.
  void on_peer_change(app::PeerWatch::Change change, double silent_s, bool lockstep);
  void publish_safety(const std::string& arm_id, const Arm& arm, msg::SafetyEventKind kind,
                      const std::string& reason, double since_s);

  const ArmFactory& factory_;
  const NodeOptions options_;
  app::ShutdownSignal* shutdown_;
  std::atomic<int> exit_code_{0};
  const std::chrono::nanoseconds deadline_;
  NodeCounters counters_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<std::string, Inbox> inbox_;  // guarded by mutex_
  // The newest fzm/sim/clock (guarded by mutex_; the worker copies them):
  // under a lockstep clock step k waits for the target its manifest names.
  std::optional<std::uint64_t> clock_step_;
  lockstep::Manifest manifest_;
  bool protocol_ = false;  // a stamped state has come: no wall-clock stops (the simulator waits and counts)
  bool stop_ = false;      // guarded by mutex_
  bool dirty_ = false;     // guarded by mutex_: something arrived
  app::PeerWatch sim_watch_;                        // guarded by mutex_
  std::optional<dds::GuidPrefix> sim_participant_;  // guarded by mutex_
  bool sim_back_ = false;                           // guarded by mutex_: heard again after a loss

  std::map<std::string, Arm> arms_;  // worker only
  dds::Writer<msg::JointCommand> command_writer_;
  dds::Writer<msg::ArmStatus> status_writer_;
  dds::Writer<msg::SafetyEvent> safety_writer_;
  std::unique_ptr<dds::Reader<msg::ArmState>> state_reader_;
  std::unique_ptr<dds::Reader<msg::LinkProximity>> proximity_reader_;
  std::unique_ptr<dds::Reader<msg::ArmTarget>> target_reader_;
  std::unique_ptr<dds::Reader<msg::RobotDescription>> description_reader_;
  std::unique_ptr<dds::Reader<msg::Clock>> clock_reader_;
  std::unique_ptr<dds::Reader<msg::Heartbeat>> heartbeat_reader_;
  std::thread thread_;
};

/// Conversions at the edge (tested without a participant).
LinkSense to_sense(const msg::LinkDistance& d);
Target to_target(const msg::ArmTarget& t);
msg::ArmMotionState to_msg(MotionState state);

}  // namespace fzm::arm
