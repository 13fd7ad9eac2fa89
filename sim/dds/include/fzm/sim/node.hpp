#pragma once
// fzm-sim's DDS node: owns the clock and steps a Simulation, publishing
// the clock, robots' states and scans, arms' states and link proximity,
// the world and collision events; subscribing drive and joint commands,
// world commands and mission status; publishing the scenario's goals as
// scenario director. Protocol and topic table: docs/sim.md.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "fzm/app/service.hpp"
#include "fzm/lockstep/lockstep.hpp"
#include "fzm/sim/simulation.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::sim {

struct NodeOptions {
  std::string scenario_file;
  std::string mode;  // "", "lockstep" or "realtime": overrides the scenario
  std::string summary_file;
  std::optional<std::uint64_t> step_limit;
  std::optional<double> step_timeout_s;
  std::optional<double> startup_timeout_s;
  std::optional<double> realtime_factor;
  // Replaces the scenario's `lockstep: {participants}`; {"none"}: none.
  std::vector<std::string> participants;
  // Before step 0, wait (up to the startup timeout) until the state topics
  // have this many readers: a logger or a test that must see the whole run.
  int min_subscribers = 0;
  // Before step 0, also wait until each fzm-logger of these names reports
  // ready on fzm/logger/status (its readers have matched every writer it was
  // told to await) and each of this node's writers on a topic it records has
  // matched that logger's reader. An fzm-foxglove reports there too, under
  // its own name (docs/foxglove.md). Empty: no logger is awaited.
  std::vector<std::string> await_logger;
  double resend_interval_s = 0.25;  // lockstep: republish a step's data while waiting this long
  // Replaces every robot's and arm's command_timeout_s (docs/sim.md, "Safe stop").
  std::optional<double> command_timeout_s;
};

class SimNode : public app::Service {
 public:
  SimNode();
  ~SimNode() override;

  void add_options(CLI::App& app) override;
  void configure(app::ServiceContext& context) override;
  int run(app::ServiceContext& context) override;
  void cleanup() override;

  const NodeOptions& options() const { return options_; }
  // Loads the scenario with the options' overrides applied; throws app::ConfigError.
  static Scenario load(const NodeOptions& options);

  // Opaque outside the node's sources: endpoints.hpp.
  struct Endpoints;
  struct Inbox;  // commands from listener threads, guarded by its mutex

 private:
  void publish_goals();
  void publish_step(bool with_clock, bool running);
  void publish_world();
  void publish_collisions(const std::vector<CollisionEventData>& events);
  void publish_safety_events(const std::vector<SafetyEventData>& events);
  // Lockstep: a step the barrier ended without some controllers' commands
  // times those commands out (the protocol's own rule, docs/sim.md "Safe stop").
  void expire_missing_commands();
  // Lockstep: waits for every awaited controller's command for the current
  // step, republishing it while waiting (the barrier in fzm/sim/lockstep.hpp
  // decides; it counts and logs a timeout). Returns false when the run gives
  // up: too many timeouts in a row.
  bool wait_for_commands(app::ServiceContext& context);
  void apply_commands(bool lockstep);
  // The hierarchy's samples the step's manifest covers (lockstep; real time:
  // all of them): into the state hash, arrivals to the goal check.
  void absorb_hierarchy(bool lockstep);
  // Everything written before the current step began: the participants'
  // acknowledged outputs and fzm-sim's own (docs/sim.md, "Lockstep protocol").
  lockstep::Manifest step_manifest() const;
  void drain_world_requests();
  bool wait_for_controllers(app::ServiceContext& context);
  // --await-logger: what the loggers still lack before step 0; empty: ready.
  std::string logger_waiting() const;
  void write_summary(const Summary& summary) const;

  NodeOptions options_;
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<Inbox> inbox_;
  std::unique_ptr<Endpoints> endpoints_;
  // fzm-sim's own samples (goals, world, states), stamped once per step: a
  // resend repeats the same origins. The stepping thread only.
  lockstep::OutputLedger ledger_{std::string(lockstep::kSimulator)};
  std::map<std::string, lockstep::Origin> state_origin_;  // per robot, of stamped_step_
  std::map<std::string, lockstep::Origin> arm_origin_;    // per arm, of stamped_step_
  std::optional<std::uint64_t> stamped_step_;
  std::deque<std::string> arrived_;   // robots whose mission arrived, for the next step
  std::vector<std::string> missing_;  // lockstep: who the barrier's last timeout went without
};

}  // namespace fzm::sim
