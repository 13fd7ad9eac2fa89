#pragma once
/// @file
/// The DDS edge of fzm-navigator: keyed MobileState, RangeScan and LocalGoal
/// in (any number of robots in one process), DriveCommand and
/// NavigationStatus out, one of each per robot per step, stamped with the
/// step of the scan they answer. Messages become plain core structs here and
/// nowhere else.
///
/// Threads: the readers' callbacks run on middleware threads; everything
/// they share (the robots' table) is guarded by `mutex_`. poll() runs on the
/// service's thread and takes the same lock. Counters are atomic.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "fzm/app/peer_options.hpp"
#include "fzm/app/peer_watch.hpp"
#include "fzm/app/service.hpp"
#include "fzm/contract/catalogue.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/lockstep/lockstep.hpp"
#include "fzm/navigator/navigator.hpp"
#include "fzm/navigator/platform.hpp"

namespace fzm::navigator {

struct NodeOptions {
  std::set<std::string> robots;             ///< serve only these ids; empty = every robot seen
  std::string lockstep_name = "navigator";  ///< its name in the lockstep (StepAck, origins)
  bool exit_on_clock_end = false;           ///< ask for shutdown when fzm/sim/clock says running = false
  /// Peer loss (docs/navigator.md, "Peer loss"): wall-clock seconds without
  /// anything from fzm-sim (clock, state, scan, its heartbeat) before every
  /// robot is reported NAV_STOPPED with the reason on fzm/system/safety_event,
  /// and, with exit_on_clock_end, before the process exits (status 3).
  double peer_timeout_s = 1.5;
  double peer_exit_after_s = 5.0;
  /// Read state and scan best-effort (the simulator's writers stay
  /// reliable; a best-effort reader matches them): no heartbeat,
  /// acknowledgement or writer-proxy work per sample, the step near one
  /// round trip (docs/measured.md, "Control loop over DDS"), but a lost
  /// input is not repaired: in real time the step is answered with a stop
  /// past input_deadline_s, in lockstep the simulator's resend answers it.
  /// For a navigator on the simulator's host only (inputs_best_effort()).
  bool best_effort_inputs = false;
};

/// `--inputs`: reliable, best-effort, or auto — best-effort exactly when the
/// participant's transport is the built-in loopback one (every writer is on
/// this host, over shared memory, where nothing is lost but to a full port
/// queue), reliable when a profile file decides the transport (it may cross
/// lossy links, where a lockstep run would wait 0.25 s for each lost input's
/// resend: docs/deploy.md, "Loss"). Throws std::invalid_argument on another
/// word.
bool inputs_best_effort(std::string_view inputs, bool loopback_only);

struct NodeCounters {
  std::atomic<std::uint64_t> steps{0};          ///< commands answering a complete step
  std::atomic<std::uint64_t> repeats{0};        ///< a step sent again, answered again
  std::atomic<std::uint64_t> late_stops{0};     ///< a step's inputs incomplete past the deadline
  std::atomic<std::uint64_t> silence_stops{0};  ///< a robot's inputs silent past the deadline
  std::atomic<std::uint64_t> peer_lost{0};      ///< times fzm-sim was reported lost
  std::atomic<std::uint64_t> write_failures{0};
  std::atomic<std::uint64_t> callback_errors{0};
};

class NavigatorNode {
 public:
  using Clock = std::chrono::steady_clock;

  /// Creates the readers and writers; `shutdown` is asked to stop when the
  /// clock ends (NodeOptions::exit_on_clock_end).
  NavigatorNode(dds::Participant& participant, const NavigatorParams& params,
                const ControllerSet& controllers, NodeOptions options,
                app::ShutdownSignal* shutdown = nullptr);
  ~NavigatorNode();
  NavigatorNode(const NavigatorNode&) = delete;
  NavigatorNode& operator=(const NavigatorNode&) = delete;

  /// Deadline checks (wall clock): answers a step whose inputs are still
  /// incomplete past input_deadline_s with a stop, and commands a stop once
  /// when a robot's inputs go silent for that long. Not under a lockstep
  /// clock (one with a manifest): there the simulator waits and counts.
  void poll(Clock::time_point now);

  const NodeCounters& counters() const { return counters_; }
  /// 0, or app::kExitPeerLost once it gave up on a silent simulator.
  int exit_code() const { return exit_code_.load(); }
  std::size_t robot_count() const;
  /// Matched writers on the state/scan topics (tests, diagnostics).
  std::size_t matched_inputs() const;

 private:
  struct Robot;
  Robot* robot_locked(std::string_view id);
  void on_state(const msg::MobileState& s, const dds::SampleMeta& meta);
  void on_scan(const msg::RangeScan& s, const dds::SampleMeta& meta);
  void on_goal(const msg::LocalGoal& g);
  void on_clock(const msg::Clock& c, const dds::SampleMeta& meta);
  void on_description(const msg::RobotDescription& d);
  void try_step_locked(Robot& r, Clock::time_point now);
  // Lockstep: logs, once per step, what a robot's pending step still lacks.
  void report_waits_locked(Clock::time_point now);
  bool serves(std::string_view id) const;
  void apply_goal_locked(const msg::LocalGoal& g);
  // Acknowledges `step` once every robot it serves that the step's manifest
  // names has answered it (lockstep participants only).
  void acknowledge_locked(std::uint64_t step);
  // The robot's confirmed tracks on fzm/nav/tracks (tracking on only).
  void publish_tracks_locked(const Robot& r, std::uint64_t step, std::int64_t stamp_ns,
                             const Tracker& tracker);
  // `remember`: the answer a repeat of this step gets (not for silence stops).
  void publish_locked(Robot& r, std::uint64_t step, std::int64_t stamp_ns, const StepOutput& out,
                      bool remember = true);
  template <class F>
  void guarded(F&& f) noexcept;
  // Something from fzm-sim (the writer's participant is the simulator's).
  void heard_sim_locked(const dds::SampleMeta& meta, Clock::time_point now);
  void on_heartbeat(const dds::SampleMeta& meta);
  void poll_peer_locked(Clock::time_point now);
  void publish_safety_locked(const Robot& r, msg::SafetyEventKind kind, const std::string& reason,
                             double since_s);

  const NavigatorParams params_;
  const ControllerSet controllers_;
  const NodeOptions options_;
  app::ShutdownSignal* shutdown_;
  NodeCounters counters_;
  std::atomic<double> dt_s_{0.0};  // from fzm/sim/clock; 0 until known

  mutable std::mutex mutex_;  // guards robots_ and the lockstep state below
  std::map<std::string, std::unique_ptr<Robot>, std::less<>> robots_;
  // Robot descriptions seen (fzm/sim/robot_description, latched): a robot
  // served after its description came is driven with it (platform.hpp).
  std::map<std::string, PlatformDescription, std::less<>> platforms_;
  // The lockstep protocol (docs/sim.md): goals held until the step whose
  // manifest covers them, the newest clock's manifest, and what it wrote.
  lockstep::HeldInputs<msg::LocalGoal> goals_{contract::topic_rank, contract::keeps_newest_only};
  std::optional<std::uint64_t> clock_step_;
  lockstep::Manifest manifest_;
  lockstep::OutputLedger ledger_;
  bool protocol_ = false;  // a state stamped by a lockstep simulator has come (before its first clock too)
  app::PeerWatch sim_watch_;
  std::optional<dds::GuidPrefix> sim_participant_;  // of the newest clock, state or scan
  std::atomic<int> exit_code_{0};

  // Writers before readers: readers are destroyed first, so no callback
  // runs against a destroyed writer.
  std::unique_ptr<dds::Writer<msg::DriveCommand>> command_;
  std::unique_ptr<dds::Writer<msg::NavigationStatus>> status_;
  std::unique_ptr<dds::Writer<msg::TrackedObstacles>> tracks_;  // writes only when tracking is on
  std::unique_ptr<dds::Writer<msg::StepAck>> ack_;
  std::unique_ptr<dds::Writer<msg::SafetyEvent>> safety_;
  std::unique_ptr<dds::Reader<msg::Heartbeat>> heartbeat_reader_;
  std::unique_ptr<dds::ReaderBase> state_reader_;  // node.cpp's InputReader
  std::unique_ptr<dds::ReaderBase> scan_reader_;
  std::unique_ptr<dds::Reader<msg::LocalGoal>> goal_reader_;
  std::unique_ptr<dds::Reader<msg::Clock>> clock_reader_;
  std::unique_ptr<dds::Reader<msg::RobotDescription>> description_reader_;
};

/// fzm-navigator as an fzm::app::Service: options, parameter file, node,
/// deadline loop.
class NavigatorService final : public app::Service {
 public:
  void add_options(CLI::App& app) override;
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;
  void cleanup() override;

 private:
  std::string params_file_;
  std::string speed_mode_;
  std::string escape_;
  std::string plan_search_;
  double input_deadline_s_ = 0;  // 0: the file's
  std::vector<std::string> robots_;
  app::PeerOptions peer_;
  std::string lockstep_name_ = "navigator";
  std::string inputs_ = "auto";
  std::unique_ptr<NavigatorNode> node_;
};

}  // namespace fzm::navigator
