// The navigator's contract (docs/navigator.md, "Contract"), clause by clause.
// The kit plays the simulator (fake_sim.hpp): legacy clauses send each
// sample once and without the lockstep protocol, as a plain driver does;
// `lockstep.*` clauses speak the protocol as fzm-sim does. Checks are on
// signs, states and the protocol, never on one implementation's numbers.
#include "fzm/conform/roles.hpp"

#include <cmath>
#include <csignal>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <thread>

#include <spdlog/fmt/fmt.h>

#include "fzm/conform/fake_sim.hpp"

namespace fzm::conform {
namespace {

using namespace std::chrono_literals;
using Pose = FakeSim::Pose;

// How long a navigator may take to match the contract's topics. A process
// on another DDS implementation may learn a Fast DDS writer about a second
// after the writer reported the match (docs/conformance.md).
constexpr auto kMatchTimeout = 30s;
constexpr auto kAnswer = 10s;  // for one step's answer

// Starts the target with `args` and waits until it matches every topic of
// the contract this simulator plays.
void start(ClauseRun& run, FakeSim& sim, const std::vector<std::string>& args = {}) {
  run.start_and_match(
      args, [&sim](std::chrono::milliseconds poll) { return sim.wait_matched(poll); },
      [&sim] { return sim.endpoint_report(); }, kMatchTimeout);
}

// Steps robot `id` (at `pose`, clear ring) until its status reports goal
// `goal_id`: the goal travels on its own topic, so it may come a few steps
// after the first state. The first step that saw it, or nullopt.
std::optional<std::uint64_t> step_until_goal_seen(FakeSim& sim, const std::string& id, std::uint32_t goal_id,
                                                  const Pose& pose, std::uint64_t& k) {
  for (int i = 0; i < 200; ++i, ++k) {
    sim.clock(k);
    sim.step(id, k, pose);
    const auto st = sim.status(id, k, kAnswer);
    if (!st) return std::nullopt;
    if (st->goal_id() == goal_id && st->state() != msg::NAV_IDLE) return k;
  }
  return std::nullopt;
}

void require_goal_seen(ClauseRun& run, FakeSim& sim, const std::string& id, std::uint32_t goal_id,
                       const Pose& pose, std::uint64_t& k) {
  run.check().require(step_until_goal_seen(sim, id, goal_id, pose, k).has_value(),
                      fmt::format("no status of {} named goal {} (not idle) within 200 steps", id, goal_id));
}

void answers_every_step(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.goal("r1", 1, 0.0, 5.0);  // from the origin heading +x: 90 deg to the left
  std::uint64_t k = 0;
  require_goal_seen(run, sim, "r1", 1, {}, k);
  for (std::uint64_t j = k + 1; j < k + 20; ++j) {
    sim.clock(j);
    sim.step("r2", j, {3.0, 3.0, 0.0, 0.0}, {}, j % 2 == 0);
    sim.step("r1", j, {}, {}, j % 2 == 1);
    for (const std::string id : {"r1", "r2"}) {
      const auto cmd = sim.command(id, j, kAnswer);
      c.require(cmd.has_value(), fmt::format("no command for {} step {} within 10 s", id, j));
      c.expect(cmd->step() == j, fmt::format("{}'s command for step {} says step {}", id, j, cmd->step()));
      c.expect(std::isfinite(cmd->delta_heading_rad()) && std::isfinite(cmd->delta_speed_mps()),
               fmt::format("{} step {}: a command not finite", id, j));
      c.expect(std::abs(cmd->delta_heading_rad()) <= std::numbers::pi,
               fmt::format("{} step {}: |delta_heading_rad| = {} > pi", id, j, cmd->delta_heading_rad()));
      c.expect(cmd->valid_for_s() > 0.0 && cmd->valid_for_s() <= 60.0,
               fmt::format("{} step {}: valid_for_s = {} not in (0, 60]", id, j, cmd->valid_for_s()));
      const auto st = sim.status(id, j, kAnswer);
      c.require(st.has_value(), fmt::format("no status for {} step {}", id, j));
      if (id == "r1") {
        c.expect(cmd->delta_heading_rad() > 0.0, fmt::format("step {}: the goal is on the left, yet "
                                                             "delta_heading_rad = {}",
                                                             j, cmd->delta_heading_rad()));
        c.expect(
            cmd->delta_speed_mps() > 0.0,
            fmt::format("step {}: at rest with a goal, delta_speed_mps = {}", j, cmd->delta_speed_mps()));
        c.expect(st->state() == msg::NAV_MOVING, fmt::format("step {}: r1 not NAV_MOVING", j));
        c.expect(st->goal_id() == 1u, fmt::format("step {}: r1's status names goal {}", j, st->goal_id()));
        c.expect(std::abs(st->distance_to_goal_m() - 5.0) < 1e-6,
                 fmt::format("step {}: distance_to_goal_m = {}, the goal is 5 m away", j,
                             st->distance_to_goal_m()));
        c.expect(std::isinf(st->nearest_obstacle_m()),
                 fmt::format("step {}: nothing in range, yet nearest_obstacle_m = {}", j,
                             st->nearest_obstacle_m()));
      } else {
        c.expect(st->state() == msg::NAV_IDLE, fmt::format("step {}: r2 (no goal) not NAV_IDLE", j));
        c.expect(cmd->delta_speed_mps() <= 0.0,
                 fmt::format("step {}: r2 (no goal) delta_speed_mps = {} > 0", j, cmd->delta_speed_mps()));
      }
    }
  }
  for (std::uint64_t j = k + 1; j < k + 20; ++j) {
    for (const std::string id : {"r1", "r2"}) {
      const auto n = sim.commands_at(id, j);
      c.expect(n == 1u, fmt::format("{} step {} answered {} times", id, j, n));
    }
  }
  c.note(fmt::format("steps {}..{} of r1 and r2 answered", k + 1, k + 19));
}

void avoids_the_nearest_obstacle(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.goal("r1", 7, 10.0, 0.0);
  std::uint64_t k = 0;
  const Pose moving{0, 0, 0, 0.4};
  require_goal_seen(run, sim, "r1", 7, moving, k);
  std::vector<float> ranges(16, std::numeric_limits<float>::infinity());
  ranges[1] = 0.35f;  // 22.5 deg to the left
  ++k;
  sim.clock(k);
  sim.step("r1", k, moving, ranges);
  const auto cmd = sim.command("r1", k, kAnswer);
  const auto st = sim.status("r1", k, kAnswer);
  c.require(cmd && st, "no command or status for the step with the obstacle");
  c.expect(cmd->delta_heading_rad() < 0.0,
           fmt::format("obstacle ahead-left at 0.35 m: delta_heading_rad = {} "
                       "(must turn right, < 0)",
                       cmd->delta_heading_rad()));
  c.expect(cmd->delta_speed_mps() < 0.0,
           fmt::format("obstacle at 0.35 m: delta_speed_mps = {} (must slow down)", cmd->delta_speed_mps()));
  c.expect(std::abs(st->nearest_obstacle_m() - 0.35) < 1e-5,
           fmt::format("nearest_obstacle_m = {}, the reading was 0.35 m", st->nearest_obstacle_m()));
  c.note(fmt::format("delta_heading {:.3f} rad, delta_speed {:.3f} m/s", cmd->delta_heading_rad(),
                     cmd->delta_speed_mps()));
}

void arrives_and_cancels(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.goal("r1", 2, 1.0, 0.0);
  std::uint64_t k = 0;
  require_goal_seen(run, sim, "r1", 2, {0, 0, 0, 0.2}, k);
  ++k;
  sim.step("r1", k, {0.9, 0.0, 0.0, 0.2});
  auto st = sim.status("r1", k, kAnswer);
  auto cmd = sim.command("r1", k, kAnswer);
  c.require(st && cmd, "no answer to the step at the goal");
  c.expect(st->state() == msg::NAV_ARRIVED, "0.1 m from the goal (tolerance 0.3 m): not NAV_ARRIVED");
  c.expect(cmd->delta_speed_mps() < 0.0,
           fmt::format("at the goal with stop_at_goal: delta_speed_mps = {} (must brake)",
                       cmd->delta_speed_mps()));
  sim.goal("r1", 2, 1.0, 0.0, false);
  bool idle = false;
  int steps = 0;
  for (; steps < 200 && !idle; ++steps) {
    ++k;
    sim.step("r1", k, {0.9, 0.0, 0.0, 0.0});
    st = sim.status("r1", k, kAnswer);
    c.require(st.has_value(), fmt::format("no status for step {} after the cancel", k));
    idle = st->state() == msg::NAV_IDLE;
  }
  c.expect(idle, "a cancelled goal (active = false): not NAV_IDLE within 200 steps");
  c.note(fmt::format("idle {} step(s) after the cancel", steps));
}

void incomplete_step_answered_with_stop(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.goal("r1", 3, 10.0, 0.0);
  std::uint64_t k = 0;
  require_goal_seen(run, sim, "r1", 3, {0, 0, 0, 0.3}, k);
  ++k;
  sim.state("r1", k, {0.1, 0, 0, 0.3});  // the scan never comes
  const auto cmd = sim.command("r1", k, kAnswer);
  c.require(cmd.has_value(),
            "a state without its scan was not answered within 10 s (input_deadline_s is 0.5 s)");
  const auto st = sim.status("r1", k, kAnswer);
  c.require(st.has_value(), "the stop for a state without its scan came without a status");
  c.expect(st->state() == msg::NAV_STOPPED, "the answer to a half step is not NAV_STOPPED");
  c.expect(std::abs(cmd->delta_speed_mps() + 0.3) < 1e-9,
           fmt::format("the stop's delta_speed_mps = {}, must be -speed (-0.3)", cmd->delta_speed_mps()));
  c.expect(cmd->delta_heading_rad() == 0.0,
           fmt::format("the stop's delta_heading_rad = {}, must be 0", cmd->delta_heading_rad()));
}

void silent_inputs_command_a_stop(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.goal("r1", 4, 10.0, 0.0);
  std::uint64_t k = 0;
  require_goal_seen(run, sim, "r1", 4, {0, 0, 0, 0.3}, k);
  c.require(sim.command("r1", k, kAnswer).has_value(), "no command for the last complete step");
  // The answer to step k, then a second sample for k: the stop.
  eventually([&] { return sim.all_statuses("r1", k).size() >= 2; }, kAnswer);
  const auto cmds = sim.all_commands("r1", k);
  const auto sts = sim.all_statuses("r1", k);
  c.require(sts.size() >= 2, "inputs silent after a complete step: no second status (the stop) within 10 s");
  c.require(cmds.size() == 2u,
            fmt::format("{} command(s) for the last step, expected the answer and one stop", cmds.size()));
  c.expect(sts[0].state() == msg::NAV_MOVING, "the answer to the last step is not NAV_MOVING");
  c.expect(sts[1].state() == msg::NAV_STOPPED, "the status after the silence is not NAV_STOPPED");
  c.expect(std::abs(cmds[1].delta_speed_mps() + 0.3) < 1e-9,
           fmt::format("the stop's delta_speed_mps = {}, must be -speed (-0.3)", cmds[1].delta_speed_mps()));
  c.expect(cmds[1].delta_heading_rad() == 0.0, "the stop turns");
}

void repeated_step_answered_again(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.goal("r1", 5, 0.0, 5.0);
  std::uint64_t k = 0;
  require_goal_seen(run, sim, "r1", 5, {}, k);
  c.require(sim.command("r1", k, kAnswer).has_value(), "no command for the step");
  sim.step("r1", k, {});
  eventually([&] { return sim.commands_at("r1", k) >= 2; }, kAnswer);
  const auto cmds = sim.all_commands("r1", k);
  c.require(cmds.size() >= 2, "a step sent again was not answered again within 10 s");
  c.expect(cmds[0].delta_heading_rad() == cmds[1].delta_heading_rad() &&
               cmds[0].delta_speed_mps() == cmds[1].delta_speed_mps(),
           "the answer to a repeated step differs from the first");
}

void serves_only_named_robots(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim, {"--robot", "r1"});
  auto& c = run.check();
  for (std::uint64_t k = 0; k < 5; ++k) {
    // r2's samples go first on the same writers, so the navigator has seen
    // them when r1's command for the same step comes back.
    sim.step("r2", k, {});
    sim.step("r1", k, {});
    c.require(sim.command("r1", k, kAnswer).has_value(),
              fmt::format("--robot r1: no command for r1 step {}", k));
  }
  const auto others = sim.commands_for("r2");
  c.expect(others == 0u, fmt::format("--robot r1: {} command(s) for r2", others));
}

void exits_when_the_clock_ends(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim, {"--exit-on-clock-end"});
  auto& c = run.check();
  sim.step("r1", 0, {});
  c.require(sim.command("r1", 0, kAnswer).has_value(), "no command for step 0");
  sim.clock(1, false);
  run.require_exit(15s, "a clock with running = false (--exit-on-clock-end)");
}

void stops_on_sigterm(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  run.child().signal_group(SIGTERM);
  run.require_exit(5s, "SIGTERM");
}

void heartbeat(ClauseRun& run) {
  FakeSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  eventually([&] { return !sim.heartbeat_names().empty(); }, 5s);
  const auto names = sim.heartbeat_names();
  c.expect(!names.empty(), "no fzm/system/heartbeat within 5 s (the contract: 2 Hz)");
  for (const auto& n : names) c.note("heartbeat from '" + n + "'");
}

void lockstep_answers_from_the_manifest(ClauseRun& run) {
  FakeSim sim(run.domain(), FakeSim::Protocol::kLockstep);
  start(run, sim, {"--lockstep-name", "navigator"});
  auto& c = run.check();
  sim.goal("r1", 1, 0.0, 5.0);  // stamped step 0, as fzm-sim stamps the scenario's goals
  for (std::uint64_t k = 0; k < 20; ++k) {
    c.require(sim.lockstep_step(k, {{"r1", {}, {}}, {"r2", {3.0, 3.0, 0.0, 0.0}, {}}}, kAnswer),
              fmt::format("step {}: no command of each robot and ack within 10 s", k));
    const auto st = sim.status("r1", k, 1s);
    const auto other = sim.status("r2", k, 1s);
    c.require(st && other, fmt::format("step {}: a status missing", k));
    c.expect(st->goal_id() == 1u, fmt::format("step {}: the goal its manifest names was not used", k));
    c.expect(st->state() == msg::NAV_MOVING, fmt::format("step {}: r1 not NAV_MOVING", k));
    c.expect(other->state() == msg::NAV_IDLE, fmt::format("step {}: r2 not NAV_IDLE", k));
    c.expect(
        st->origin().writer() == "navigator" && st->origin().step() == k && st->origin().seq() == k + 1,
        fmt::format("step {}: status origin {}/{}/{}, expected navigator/{}/{} (one status of r1 per step)",
                    k, st->origin().writer().to_string(), st->origin().step(), st->origin().seq(), k, k + 1));
    const auto cmds = sim.all_commands("r1", k);
    c.require(!cmds.empty(), fmt::format("step {}: no command of r1", k));
    c.expect(cmds.front().delta_heading_rad() > 0.0, fmt::format("step {}: the goal is on the left", k));
    for (const auto& cmd : cmds)
      c.expect(cmd.delta_heading_rad() == cmds.front().delta_heading_rad(),
               fmt::format("step {}: a repeated answer differs", k));
    const auto acks = sim.acks("navigator", k);
    c.require(!acks.empty(), fmt::format("step {}: no StepAck from 'navigator'", k));
    bool listed = false;
    for (const auto& m : acks.front().outputs())
      listed = listed || (m.topic() == "fzm/nav/status" && m.key() == "r1" && m.seq() == st->origin().seq());
    c.expect(listed, fmt::format("step {}: the ack does not list r1's status", k));
  }
  c.note("20 lockstep steps of r1 and r2 answered and acknowledged");
}

void lockstep_resend_makes_up_a_lost_sample(ClauseRun& run) {
  FakeSim sim(run.domain(), FakeSim::Protocol::kLockstep);
  start(run, sim, {"--lockstep-name", "navigator"});
  auto& c = run.check();
  sim.goal("r1", 2, 10.0, 0.0);
  const Pose moving{0, 0, 0, 0.3};
  c.require(sim.lockstep_step(0, {{"r1", moving, {}}}, kAnswer), "step 0 not answered within 10 s");
  int resends = 0;
  c.require(sim.lockstep_step(1, {{"r1", moving, {}}}, kAnswer, /*drop_first_scan=*/true, &resends),
            "step 1 (its first scan lost) not answered after the re-sends");
  c.expect(resends >= 1, "step 1 was answered without its scan");
  const auto st = sim.status("r1", 1, 1s);
  c.require(st.has_value(), "no status for step 1");
  c.expect(st->state() == msg::NAV_MOVING,
           "step 1: not NAV_MOVING (a lockstep step must not time out into a stop)");
  c.expect(st->goal_id() == 2u, "step 1: the goal is not used");
  c.expect(sim.lockstep_step(2, {{"r1", moving, {}}}, kAnswer), "step 2 not answered");
  c.note(fmt::format("{} re-send(s) before step 1 was answered", resends));
}

}  // namespace

std::vector<Clause> navigator_clauses() {
  return {
      {"steps.answered-once",
       "every step k of every robot is answered once, with step == k, whichever of state and scan comes "
       "first; "
       "a goal to the left gives delta_heading > 0; no goal: NAV_IDLE, delta_speed <= 0",
       answers_every_step},
      {"steps.repeat-answered-again",
       "a step the simulator sends again is answered again with the same command",
       repeated_step_answered_again},
      {"behaviour.avoids-obstacle",
       "an obstacle close ahead-left gives delta_heading < 0 and delta_speed < 0; nearest_obstacle_m reports "
       "it",
       avoids_the_nearest_obstacle},
      {"behaviour.arrives-and-cancels", "at the goal: NAV_ARRIVED and braking; a cancelled goal: NAV_IDLE",
       arrives_and_cancels},
      {"silence.half-step-stop",
       "half a step past input_deadline_s (0.5 s): answered with a stop (delta_speed = -speed, delta_heading "
       "= 0) "
       "and NAV_STOPPED",
       incomplete_step_answered_with_stop},
      {"silence.inputs-stop", "inputs silent after a complete step: one stop command and NAV_STOPPED",
       silent_inputs_command_a_stop},
      {"options.robot", "--robot ID serves only the robots named", serves_only_named_robots},
      {"exit.clock-end", "--exit-on-clock-end: the clock's running = false ends the process with status 0",
       exits_when_the_clock_ends},
      {"exit.sigterm", "SIGTERM ends the process with status 0 within 5 s", stops_on_sigterm},
      {"heartbeat", "fzm/system/heartbeat at 2 Hz", heartbeat},
      {"lockstep.manifest",
       "lockstep: a step is answered from the samples its manifest names; command and status stamped by the "
       "navigator; a StepAck listing each status",
       lockstep_answers_from_the_manifest},
      {"lockstep.resend", "lockstep: a sample lost is made up by the simulator's re-send; no wall-clock stop",
       lockstep_resend_makes_up_a_lost_sample},
  };
}

}  // namespace fzm::conform
