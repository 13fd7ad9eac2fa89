#pragma once
// The DDS edge of fzm-planner. Two levels of the chapter's Fig. 6 live here
// side by side, and talk to each other only through topics, exactly as they
// talk to the rest of the system, so either can be replaced by another
// process (--level):
//
//   topological level   in: fzm/mission/request, fzm/mission/step_status, fzm/mobile/state
//                       out: fzm/mission/plan, fzm/mission/status, fzm/map/topological
//   geometric level     in: fzm/mission/plan, fzm/mobile/state, fzm/nav/status, fzm/sim/world,
//                           fzm/nav/tracks
//                       out: fzm/nav/local_goal, fzm/mission/step_status
//
// Lockstep (docs/sim.md, "Lockstep protocol"): every sample is held until the
// step whose fzm/sim/clock manifest covers it; then the step's samples are
// handled in the protocol's canonical order and the node acknowledges the
// step on fzm/sim/step_ack. So what either level answers for step k depends
// on what was written before step k began, never on delivery order — a
// plan written at step k reaches the geometric level at step k + 1, in this
// process as in another one. Without a manifest (real time, an older
// driver) samples are handled as they come. The navigator's tracks are no
// step's input (unstamped): in a lockstep run those measured at step k - 1
// are waited for (at most `tracks_wait_s` of wall clock, once a robot's
// tracks have been seen) and handled at step k, after the manifest's
// samples, so the run does not depend on when they arrive either.
//
// Threads: reader callbacks only push the sample onto one event queue
// (guarded by `mutex_`); process() runs on the service's thread, pops the
// events in arrival order and does all the work and all the writing. One
// thread owns every mission and executor, so none of them needs a lock, and
// a sample a level writes to the other (delivered within the process,
// possibly on the writing thread) just joins the queue behind the current
// event instead of re-entering it.
//
// Restarts (docs/planner.md, "Restarts"): the process has one epoch, fixed
// when it first needs it (instance_epoch: the lockstep step, else the wall
// clock); the topological level stamps it on plans and statuses, the
// geometric level's goal ids start from it. Silence: once heard, a simulator
// that sends no clock and no state for `sim_silence_s` of wall clock pauses
// every active mission until it is heard again.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "fzm/contract/catalogue.hpp"
#include "fzm/dds/participant.hpp"
#include "fzm/lockstep/lockstep.hpp"
#include "fzm/planner/execution.hpp"
#include "fzm/planner/mission.hpp"

namespace fzm::planner {

struct NodeOptions {
  std::string lockstep_name = "planner";  ///< its name in the lockstep (StepAck, origins)
  bool topological = true;                ///< run the topological level
  bool geometric = true;                  ///< run the geometric level
  bool door_states = true;                ///< the geometric level reads door states from fzm/sim/world
  bool tracks = true;                     ///< ... and the navigator's tracks from fzm/nav/tracks
  ExecutionParams execution;
  std::uint32_t max_replans = 10;
  double arrival_tolerance_m = 0.5;  ///< the topological level's arrival check
  double sim_silence_s = 1.5;        ///< no clock or state this long: missions paused
  double sim_exit_after_s = 5.0;     ///< ... this long: sim_gone() (exit with --exit-on-clock-end)
  double tracks_wait_s = 1.0;        ///< lockstep: wait this long (wall clock) for step k - 1's tracks
};

struct NodeCounters {
  std::atomic<std::uint64_t> events{0};
  std::atomic<std::uint64_t> plans{0};
  std::atomic<std::uint64_t> goals{0};
  std::atomic<std::uint64_t> errors{0};
};

class PlannerNode {
 public:
  PlannerNode(dds::Participant& participant, std::shared_ptr<const TopologicalMap> map, NodeOptions options);
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

  /// Handles every queued event; waits up to `wait` for the first one.
  void process(std::chrono::milliseconds wait);
  const NodeCounters& counters() const { return counters_; }
  /// fzm/sim/clock has said running = false (the end of a simulated run).
  bool clock_ended() const { return clock_ended_; }
  /// The simulator, heard at least once, has been silent for sim_silence_s.
  bool sim_silent() const { return sim_silent_; }
  /// ... for sim_exit_after_s.
  bool sim_gone() const { return sim_gone_; }
  /// This instance's epoch, once fixed (at its first mission or plan).
  std::optional<std::uint64_t> epoch() const { return epoch_; }

 private:
  using Event = std::variant<msg::NavigationRequest, msg::StepStatus, msg::Plan, msg::MobileState,
                             msg::NavigationStatus, msg::WorldObstacles, msg::TrackedObstacles, msg::Clock>;
  void hold(const Event& event);
  // Lockstep: handles the current step once its manifest's samples are in,
  // and acknowledges it; without a manifest, handles everything held.
  void advance();
  void handle_all(std::vector<Event> events);
  template <class M>
  void stamp(M& sample, std::string_view topic, const std::string& robot);
  template <class T>
  void push(const T& sample) noexcept;
  void handle(const Event& event);
  void on_request(const msg::NavigationRequest& r);
  void on_step_status(const msg::StepStatus& s);
  void on_plan(const msg::Plan& p);
  void on_state(const msg::MobileState& s);
  void on_nav_status(const msg::NavigationStatus& s);
  void on_world(const msg::WorldObstacles& w);
  void on_tracks(const msg::TrackedObstacles& t);
  // Lockstep: whether step `k` still waits for tracks measured at k - 1.
  bool tracks_pending(std::uint64_t k);
  // Lockstep: each robot's newest held tracks measured before step `k`.
  void handle_tracks(std::uint64_t k);
  void publish(const std::string& robot, const MissionOutput& out, bool stamped = true);
  void publish(const std::string& robot, const ExecutionOutput& out);
  Mission& mission(const std::string& robot);
  Executor& executor(const std::string& robot);
  std::uint64_t instance_epoch();
  void check_silence(bool heard_now);
  // Lockstep: logs, once per step, the manifest's samples that have not come.
  void report_wait(const std::vector<lockstep::Mark>& missing);
  // How many writers the reader of `topic` has matched.
  std::size_t matched_writers(std::string_view topic) const;

  std::shared_ptr<const TopologicalMap> map_;
  NodeOptions options_;
  TopologicalPlanner planner_;
  NodeCounters counters_;

  // The service thread only.
  std::map<std::string, std::unique_ptr<Mission>> missions_;
  std::map<std::string, std::unique_ptr<Executor>> executors_;
  std::map<std::string, Pose2> poses_;        // newest odometry pose per robot
  std::map<std::string, bool> gateway_open_;  // as last seen on fzm/sim/world
  lockstep::HeldInputs<Event> held_{contract::topic_rank, contract::keeps_newest_only};
  lockstep::Manifest manifest_;                // of the newest clock
  std::optional<std::uint64_t> clock_step_;    // the newest clock's step
  std::optional<std::uint64_t> acked_;         // the newest step acknowledged
  std::uint64_t step_ = 0;                     // the step being answered: its outputs' origin
  bool resent_ = false;                        // a state of the acknowledged step came again
  std::optional<std::uint64_t> waiting_step_;  // the step whose missing inputs are being timed
  std::chrono::steady_clock::time_point waiting_since_;
  bool wait_reported_ = false;
  // Lockstep: the navigator's tracks by robot, held until the step after the one they were measured at.
  std::map<std::string, std::vector<msg::TrackedObstacles>> tracks_held_;
  lockstep::AwaitedStreams tracks_awaited_;  // by robot: waited for once seen
  bool clock_ended_ = false;
  lockstep::OutputLedger ledger_;
  struct FirstClock {
    std::uint64_t step = 0;
    bool lockstep = false;  // it carried a manifest
  };
  std::optional<FirstClock> first_clock_;  // the first clock this instance saw
  std::optional<std::uint64_t> epoch_;
  bool lockstep_epoch_ = false;                                     // epoch_ came from the lockstep step
  std::optional<std::chrono::steady_clock::time_point> sim_heard_;  // last clock or state
  bool sim_silent_ = false;
  bool sim_gone_ = false;

  std::mutex mutex_;  // guards queue_
  std::condition_variable cv_;
  std::deque<Event> queue_;

  // Writers before readers: readers go first in the destructor.
  std::unique_ptr<dds::Writer<msg::Plan>> plan_writer_;
  std::unique_ptr<dds::Writer<msg::MissionStatus>> status_writer_;
  std::unique_ptr<dds::Writer<msg::TopologicalMap>> map_writer_;
  std::unique_ptr<dds::Writer<msg::LocalGoal>> goal_writer_;
  std::unique_ptr<dds::Writer<msg::StepStatus>> step_writer_;
  std::unique_ptr<dds::Writer<msg::StepAck>> ack_writer_;
  std::unique_ptr<dds::Reader<msg::Clock>> clock_reader_;
  std::unique_ptr<dds::Reader<msg::NavigationRequest>> request_reader_;
  std::unique_ptr<dds::Reader<msg::StepStatus>> step_reader_;
  std::unique_ptr<dds::Reader<msg::Plan>> plan_reader_;
  std::unique_ptr<dds::Reader<msg::MobileState>> state_reader_;
  std::unique_ptr<dds::Reader<msg::NavigationStatus>> nav_reader_;
  std::unique_ptr<dds::Reader<msg::WorldObstacles>> world_reader_;
  std::unique_ptr<dds::Reader<msg::TrackedObstacles>> tracks_reader_;
};

}  // namespace fzm::planner
