// SimNode: its options, the scenario, the waits before step 0 (controllers,
// the logger) and at each lockstep step (the barrier, fzm/sim/lockstep.hpp),
// applying commands, and the step loop. Endpoints: endpoints.cpp;
// publishing: publish.cpp; conversions to and from messages: convert.cpp.
#include "fzm/sim/node.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <utility>

#include <spdlog/spdlog.h>

#include "convert.hpp"
#include "endpoints.hpp"
#include "fzm/sim/description.hpp"
#include "fzm/sim/loader.hpp"

namespace fzm::sim {

using Clock = std::chrono::steady_clock;

SimNode::SimNode() : inbox_(std::make_unique<Inbox>()) {}
SimNode::~SimNode() = default;

void SimNode::add_options(CLI::App& app) {
  app.add_option("--scenario", options_.scenario_file, "scenario file (YAML, docs/sim.md)")->required();
  app.add_option("--mode", options_.mode, "override the scenario's clock mode")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--summary", options_.summary_file,
                 "write the run's summary (JSON) to this file at the end");
  app.add_option("--step-limit", options_.step_limit, "override the scenario's step limit")
      ->check(CLI::PositiveNumber);
  app.add_option("--step-timeout", options_.step_timeout_s, "lockstep: seconds to wait for a step's commands")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--startup-timeout", options_.startup_timeout_s,
         "lockstep: seconds to wait before step 0 for the controllers and awaited readers (overrides the "
         "scenario's clock.startup_timeout_s, default 20; a secured deployment's handshakes take longer)")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-subscribers", options_.min_subscribers,
                 "before step 0, wait for this many readers of the state topics (a logger, a test)")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
         "--await-logger", options_.await_logger,
         "before step 0, wait until the fzm-logger of this name reports ready and has matched every "
         "writer of fzm-sim it records (fzm run --record); repeatable; an fzm-foxglove reports as one "
         "(docs/foxglove.md)")
      ->allow_extra_args(false);  // one name per --await-logger
  app.add_option("--participants", options_.participants,
                 "override the scenario's lockstep participants (comma-separated; \"none\": none), e.g. "
                 "when other processes replace the scenario's")
      ->delimiter(',');
  app.add_option("--realtime-factor", options_.realtime_factor, "realtime: simulated seconds per wall second")
      ->check(CLI::PositiveNumber);
  app.add_option("--command-timeout", options_.command_timeout_s,
                 "override every robot's and arm's command_timeout_s: simulated seconds without a command "
                 "before the driver's safe stop (docs/sim.md, \"Safe stop\"; lockstep: for controllers the "
                 "barrier does not await)")
      ->check(CLI::Range(1e-3, kMaxCommandValidity_s));
}

Scenario SimNode::load(const NodeOptions& options) {
  Scenario sc;
  try {
    sc = load_scenario_file(options.scenario_file);
  } catch (const LoadError& e) {
    throw app::ConfigError(e.what());
  }
  if (options.mode == "lockstep") sc.clock.mode = ClockMode::kLockstep;
  if (options.mode == "realtime") sc.clock.mode = ClockMode::kRealtime;
  if (options.step_limit) sc.end.step_limit = *options.step_limit;
  if (options.step_timeout_s) sc.clock.step_timeout_s = *options.step_timeout_s;
  if (options.startup_timeout_s) sc.clock.startup_timeout_s = *options.startup_timeout_s;
  if (options.realtime_factor) sc.clock.realtime_factor = *options.realtime_factor;
  if (options.command_timeout_s) {
    for (auto& r : sc.world.robots) r.command_timeout_s = *options.command_timeout_s;
    for (auto& a : sc.world.arms) a.command_timeout_s = *options.command_timeout_s;
  }
  if (!options.participants.empty()) {
    sc.wait_participants.clear();
    for (const auto& p : options.participants)
      if (p != "none" && !p.empty()) sc.wait_participants.push_back(p);
  }
  return sc;
}

void SimNode::configure(app::ServiceContext& context) {
  try {
    sim_ = std::make_unique<Simulation>(load(options_), context.shutdown.stop_token());
  } catch (const SimulationStopped& e) {
    throw app::Interrupted(e.what());
  }
  const auto& sc = sim_->scenario();
  inbox_->lockstep = std::make_unique<Lockstep>(
      Lockstep::Config{sc.wait_robots, sc.wait_arms, sc.wait_participants, sc.clock.step_timeout_s,
                       options_.resend_interval_s, sc.clock.max_consecutive_timeouts,
                       // Participants may still be starting at step 0 (a planner loads its map).
                       sc.wait_participants.empty() ? 0.0 : sc.clock.startup_timeout_s});
  endpoints_ = std::make_unique<Endpoints>(context.participant, *inbox_, options_.await_logger);
  spdlog::info("scenario '{}': {} robot(s), {} arm(s), {} bodies, {} OctoMap leaves, {} mode",
               sim_->scenario().name, sim_->robots().size(), sim_->arms().size(), sim_->model().size(),
               sim_->model().octree_leaves(),
               sim_->scenario().clock.mode == ClockMode::kLockstep ? "lockstep" : "realtime");
}

void SimNode::cleanup() {
  endpoints_.reset();
}

void SimNode::drain_world_requests() {
  std::deque<msg::WorldCommand> world;
  std::deque<std::string> arrived;
  {
    std::lock_guard lock(inbox_->mutex);
    world.swap(inbox_->world);
  }
  arrived.swap(arrived_);
  for (const auto& c : world) {
    std::string error;
    if (auto change = convert::from_msg(c, error)) {
      sim_->request_change(std::move(*change));
    } else {
      spdlog::warn("world command {} refused: {}", c.command_id(), error);
    }
  }
  for (const auto& id : arrived) sim_->mission_arrived(id);
}

std::string SimNode::logger_waiting() const {
  std::lock_guard lock(inbox_->mutex);
  std::string out;
  auto add = [&out](const std::string& what) { out += (out.empty() ? "" : ", ") + what; };
  for (const auto& name : options_.await_logger) {
    const auto it = inbox_->loggers.find(name);
    if (it == inbox_->loggers.end() || !it->second.seen) {
      add("no status from fzm-logger '" + name + "'");
      continue;
    }
    const auto& l = it->second;
    // Both halves of each match: the logger's readers have matched the
    // writers it awaits (its `ready`), and each writer here has matched the
    // logger's reader (this side), else step 0 could go to a reader that
    // does not know it yet and be lost.
    if (!l.ready) add("fzm-logger '" + name + "' not ready");
    for (const auto& [topic, writer] : endpoints_->writers()) {
      if (std::find(l.topics.begin(), l.topics.end(), topic) == l.topics.end()) continue;
      if (!writer->events().readers.any_of_participant(l.participant))
        add(std::string(topic) + " writer not matched by '" + name + "'");
    }
  }
  return out;
}

bool SimNode::wait_for_controllers(app::ServiceContext& context) {
  const auto& sc = sim_->scenario();
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(sc.clock.startup_timeout_s));
  const auto needed = static_cast<std::size_t>(options_.min_subscribers);
  auto ready = [&] {
    if (!sc.world.robots.empty() && endpoints_->mobile_state.matched() < needed) return false;
    if (!sc.world.arms.empty() && endpoints_->arm_state.matched() < needed) return false;
    if (!sc.wait_robots.empty() &&
        (endpoints_->drive.matched() == 0 || endpoints_->mobile_state.matched() == 0))
      return false;
    if (!sc.wait_arms.empty() && (endpoints_->joint.matched() == 0 || endpoints_->arm_state.matched() == 0))
      return false;
    if (!sc.wait_participants.empty() && endpoints_->step_ack.matched() == 0) return false;
    return options_.await_logger.empty() || logger_waiting().empty();
  };
  while (!ready()) {
    if (Clock::now() >= deadline || context.shutdown.requested()) return false;
    context.shutdown.wait_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool SimNode::wait_for_commands(app::ServiceContext& context) {
  std::unique_lock lock(inbox_->mutex);
  Lockstep& barrier = *inbox_->lockstep;
  barrier.begin(sim_->step(), Clock::now());
  for (;;) {
    const auto now = Clock::now();
    // The samples the participants say they wrote that fzm-sim reads (the
    // ones it hashes) must be here before the step ends.
    barrier.set_inputs_complete(inbox_->hierarchy.missing(barrier.outputs(), {}).empty());
    const auto next = barrier.poll(now);
    if (next == Lockstep::Next::kAdvance) return true;
    if (next == Lockstep::Next::kTimeout) {
      missing_ = barrier.missing();
      return !barrier.give_up();
    }
    if (context.shutdown.requested()) return true;  // the caller ends the run
    if (next == Lockstep::Next::kResend) {
      lock.unlock();
      publish_step(false, true);
      lock.lock();
      continue;
    }
    inbox_->cv.wait_until(lock, std::min(barrier.wake_at(), now + std::chrono::milliseconds(50)));
  }
}

void SimNode::expire_missing_commands() {
  for (const auto& who : std::exchange(missing_, {})) {
    const auto slash = who.find('/');
    if (slash == std::string::npos) continue;  // a participant's acknowledgement, not a command
    const std::string kind = who.substr(0, slash), id = who.substr(slash + 1);
    if (kind == "robot") {
      if (const int i = sim_->robot_index(id); i >= 0)
        sim_->expire_robot_command(static_cast<std::size_t>(i),
                                   "lockstep step timed out without its command");
    } else if (kind == "arm") {
      if (const int i = sim_->arm_index(id); i >= 0)
        sim_->expire_arm_command(static_cast<std::size_t>(i), "lockstep step timed out without its command");
    }
  }
}

void SimNode::apply_commands(bool lockstep) {
  const std::uint64_t k = sim_->step();
  std::lock_guard lock(inbox_->mutex);
  const Lockstep& barrier = *inbox_->lockstep;
  for (auto& [id, slot] : inbox_->robots) {
    const int index = sim_->robot_index(id);
    auto& applied = endpoints_->applied["robot/" + id];
    if (index < 0 || slot.seq == applied) continue;
    // Stale: an awaited controller's answer to an earlier step.
    if (lockstep && !barrier.applies(Lockstep::robot(id), slot.drive.step())) continue;
    applied = slot.seq;
    const DriveInput in = convert::from_msg(slot.drive);
    if (!sim_->command_robot(static_cast<std::size_t>(index), in)) {
      spdlog::warn("step {}: drive command for {} refused: {}", k, id,
                   check_drive(sim_->robots()[static_cast<std::size_t>(index)].spec(), in).value_or("?"));
    }
  }
  for (auto& [id, slot] : inbox_->arms) {
    const int index = sim_->arm_index(id);
    auto& applied = endpoints_->applied["arm/" + id];
    if (index < 0 || slot.seq == applied) continue;
    if (lockstep && !barrier.applies(Lockstep::arm(id), slot.joint.step())) continue;
    applied = slot.seq;
    const JointInput in = convert::from_msg(slot.joint);
    if (!sim_->command_arm(static_cast<std::size_t>(index), in)) {
      spdlog::warn("step {}: joint command for {} refused: {}", k, id,
                   check_joint(sim_->arms()[static_cast<std::size_t>(index)].spec(), in).value_or("?"));
    }
  }
}

lockstep::Manifest SimNode::step_manifest() const {
  lockstep::Manifest m;
  {
    std::lock_guard lock(inbox_->mutex);
    m = inbox_->lockstep->outputs();
  }
  m.merge(ledger_.marks());
  return m;
}

void SimNode::absorb_hierarchy(bool lockstep) {
  std::vector<Inbox::Observed> seen;
  // The barrier has closed: no awaited participant writes before the next
  // clock, so the manifest cannot move between these two locks.
  const lockstep::Manifest m = lockstep ? step_manifest() : lockstep::Manifest();
  {
    std::lock_guard lock(inbox_->mutex);
    seen = lockstep ? inbox_->hierarchy.release(m) : inbox_->hierarchy.release_all();
  }
  for (const auto& o : seen) {
    if (o.digest != 0) sim_->fold_into_hash(o.digest);
    if (!o.arrived.empty()) arrived_.push_back(o.arrived);
  }
}

void SimNode::write_summary(const Summary& summary) const {
  if (options_.summary_file.empty()) return;
  std::ofstream out(options_.summary_file);
  out << to_json(summary) << "\n";
  out.close();
  if (!out) spdlog::error("cannot write the summary to '{}'", options_.summary_file);
}

int SimNode::run(app::ServiceContext& context) {
  const auto& sc = sim_->scenario();
  const bool lockstep = sc.clock.mode == ClockMode::kLockstep;
  const auto wall_start = Clock::now();
  std::optional<EndReason> end;
  publish_descriptions(endpoints_->description, sc.world);  // latched: before anyone has to wait for it
  if ((options_.min_subscribers > 0 || !options_.await_logger.empty() ||
       (lockstep && !(sc.wait_robots.empty() && sc.wait_arms.empty()))) &&
      !wait_for_controllers(context)) {
    spdlog::error(
        "no controller appeared within {} s (readers of states: mobile {}, arm {}; command writers: "
        "drive {}, joint {}{}{})",
        sc.clock.startup_timeout_s, endpoints_->mobile_state.matched(), endpoints_->arm_state.matched(),
        endpoints_->drive.matched(), endpoints_->joint.matched(), options_.await_logger.empty() ? "" : "; ",
        options_.await_logger.empty() ? "" : logger_waiting());
    end = context.shutdown.requested() ? EndReason::kInterrupted : EndReason::kControllersSilent;
  }
  publish_goals();
  publish_collisions(sim_->initial_events());
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(static_cast<double>(sim_->dt_ns()) * 1e-9 / sc.clock.realtime_factor));
  auto next_tick = Clock::now();
  std::uint64_t last_world_revision = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t steps_answered = 0;  // the summary's
  std::optional<std::uint64_t> first_answered;
  // Wall time only (the summary's startup_wall_s, stepping_wall_s,
  // barrier_wait_s): nothing here reaches the simulation or its hash.
  std::optional<Clock::time_point> stepping_start;
  Clock::duration barrier_wait{0};
  while (!end) {
    drain_world_requests();
    std::vector<std::string> errors;
    sim_->begin_step(&errors);
    for (const auto& e : errors) spdlog::warn("step {}: world change refused: {}", sim_->step(), e);
    if (sim_->world_revision() != last_world_revision ||
        (sim_->has_moving_obstacles() && sim_->step() % 10 == 0)) {
      publish_world();
      last_world_revision = sim_->world_revision();
    }
    publish_step(true, true);
    if (lockstep) {
      const auto waiting = Clock::now();
      const bool go_on = wait_for_commands(context);
      const auto answered = Clock::now();
      if (!stepping_start) {
        stepping_start = answered;  // step 0's barrier includes the controllers' start: not a step's wait
        // fzm-bench-fleet starts its CPU count of the steps at this line.
        spdlog::info("step 0 answered, stepping from {:.3f} s after the start",
                     std::chrono::duration<double>(answered - wall_start).count());
      } else {
        barrier_wait += answered - waiting;
      }
      if (!go_on) {
        end = EndReason::kControllersSilent;
        break;
      }
    } else {
      next_tick += period;
      const auto now = Clock::now();
      if (next_tick > now)
        context.shutdown.wait_for(next_tick - now);
      else
        next_tick = now;  // behind: do not try to catch up
    }
    if (context.shutdown.requested()) {
      end = EndReason::kInterrupted;
      break;
    }
    {
      std::lock_guard lock(inbox_->mutex);
      if (inbox_->lockstep->controllers_answered(sim_->step()) && steps_answered++ == 0)
        first_answered = sim_->step();
    }
    absorb_hierarchy(lockstep);
    apply_commands(lockstep);
    expire_missing_commands();
    publish_collisions(sim_->advance());
    publish_safety_events(sim_->safety_events());
    end = sim_->end_reason();
  }
  const auto stepping_end = Clock::now();
  // And ends it here, before the final clock lets the other processes exit.
  if (stepping_start) spdlog::info("stepping ended after step {}", sim_->step());
  // The final state, and a clock sample saying the run is over.
  publish_step(true, false);
  auto summary = summarize(*sim_, *end);
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  if (stepping_start) {
    summary.startup_wall_s = std::chrono::duration<double>(*stepping_start - wall_start).count();
    summary.stepping_wall_s = std::chrono::duration<double>(stepping_end - *stepping_start).count();
    summary.barrier_wait_s = std::chrono::duration<double>(barrier_wait).count();
  }
  std::uint64_t commands_received = 0;
  {
    std::lock_guard lock(inbox_->mutex);
    summary.lockstep_timeouts = inbox_->lockstep->timeouts();
    commands_received = inbox_->received;
  }
  summary.steps_answered = steps_answered;
  summary.first_answered_step = first_answered.value_or(summary.steps);
  write_summary(summary);
  spdlog::info("run ended: {} after {} steps ({:.2f} s simulated, {:.2f} s wall), {} collision(s), hash {}",
               to_string(*end), summary.steps, summary.sim_time_s, summary.wall_time_s, summary.collisions,
               summary.state_hash);
  // Every drive and joint command that reached fzm-sim (the intrusion tests count them: docs/deploy.md).
  spdlog::info("commands received: {}", commands_received);
  // Give reliable writers a moment to deliver the last samples.
  context.shutdown.wait_for(std::chrono::milliseconds(200));
  return static_cast<int>(*end);
}

}  // namespace fzm::sim
