// The arm controller's contract (docs/arm.md, "Contract"), clause by clause.
// The kit plays the simulator (fake_arm_sim.hpp): most clauses send each
// sample once and without the lockstep protocol, as a plain driver does;
// `lockstep.*` clauses speak the protocol as fzm-sim does. Checks are on
// signs, states and the protocol, never on one implementation's numbers.
#include <cmath>
#include <csignal>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <spdlog/fmt/fmt.h>

#include "fzm/conform/fake_arm_sim.hpp"
#include "fzm/conform/roles.hpp"

namespace fzm::conform {
namespace {

using namespace std::chrono_literals;
using ArmInput = FakeArmSim::ArmInput;

// How long a controller may take to match the contract's topics (a process
// on another DDS implementation may learn a Fast DDS writer about a second
// after the writer reported the match: docs/conformance.md).
constexpr auto kMatchTimeout = 30s;
constexpr auto kAnswer = 10s;  // for one step's answer
const std::vector<double> kZero3{0.0, 0.0, 0.0};

// Starts the target with `args` and waits until it matches every topic of
// the contract this simulator plays, then 1 s more: a reader on another DDS
// implementation may not yet know a writer that reports it matched, and
// most clauses send each sample once.
void start(ClauseRun& run, FakeArmSim& sim, const std::vector<std::string>& args = {}) {
  run.start_and_match(
      args, [&sim](std::chrono::milliseconds poll) { return sim.wait_matched(poll); },
      [&sim] { return sim.endpoint_report(); }, kMatchTimeout);
}

bool all_zero(const std::vector<double>& v) {
  for (double x : v)
    if (x != 0.0) return false;
  return true;
}

std::string show(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{:.3f}", i ? ", " : "", v[i]);
  return s + "]";
}

const char* state_name(msg::ArmMotionState s) {
  switch (s) {
    case msg::ARM_IDLE:
      return "ARM_IDLE";
    case msg::ARM_MOVING:
      return "ARM_MOVING";
    case msg::ARM_ARRIVED:
      return "ARM_ARRIVED";
    case msg::ARM_STUCK:
      return "ARM_STUCK";
    case msg::ARM_STOPPED:
      return "ARM_STOPPED";
  }
  return "(not an ArmMotionState)";
}

// Steps every arm of `arms` (both halves, once each) from step k until each
// arm named in `targets` reports that target id in a status that is not
// ARM_IDLE: a target travels on its own topic, so it may come a few steps
// after the first state. k is then the step that saw them all.
void require_targets_seen(ClauseRun& run, FakeArmSim& sim, const std::vector<ArmInput>& arms,
                          const std::map<std::string, std::uint32_t>& targets, std::uint64_t& k) {
  for (int i = 0; i < 200; ++i, ++k) {
    for (const auto& a : arms) sim.step(a, k);
    bool seen = true;
    for (const auto& a : arms) {
      const auto st = sim.status(a.id, k, kAnswer);
      run.check().require(st.has_value(), fmt::format("no status for arm {} step {} within 10 s", a.id, k));
      const auto it = targets.find(a.id);
      if (it != targets.end())
        seen = seen && st->target_id() == it->second && st->state() != msg::ARM_IDLE &&
               st->state() != msg::ARM_STOPPED;
    }
    if (seen) return;
  }
  run.check().require(false,
                      "the targets were not reported (status target_id, not ARM_IDLE) within 200 steps");
}

// A command and a status answering step k of `arm`, both required.
std::pair<msg::JointCommand, msg::ArmStatus> require_answer(ClauseRun& run, FakeArmSim& sim,
                                                            const std::string& arm, std::uint64_t k) {
  const auto cmd = sim.command(arm, k, kAnswer);
  run.check().require(cmd.has_value(), fmt::format("no JointCommand for arm {} step {} within 10 s", arm, k));
  const auto st = sim.status(arm, k, kAnswer);
  run.check().require(st.has_value(), fmt::format("no ArmStatus for arm {} step {} within 10 s", arm, k));
  return {*cmd, *st};
}

// The shape every answer to step k has (docs/arm.md, "Lockstep").
void expect_well_formed(Check& c, const std::string& arm, std::uint64_t k, std::size_t joints,
                        const msg::JointCommand& cmd, const msg::ArmStatus& st) {
  c.expect(cmd.step() == k, fmt::format("{}'s command for step {} says step {}", arm, k, cmd.step()));
  c.expect(cmd.stamp_ns() == FakeArmSim::stamp_of(k),
           fmt::format("{} step {}: command stamp_ns {} is not the state's {}", arm, k, cmd.stamp_ns(),
                       FakeArmSim::stamp_of(k)));
  c.expect(cmd.motor_command().size() == joints, fmt::format("{} step {}: {} motor commands for {} joints",
                                                             arm, k, cmd.motor_command().size(), joints));
  for (double t : cmd.motor_command())
    c.expect(std::isfinite(t) && std::abs(t) <= 1.0,
             fmt::format("{} step {}: a motor command {} not in [-1, 1]", arm, k, t));
  c.expect(cmd.valid_for_s() > 0.0 && cmd.valid_for_s() <= 60.0,
           fmt::format("{} step {}: valid_for_s = {} not in (0, 60]", arm, k, cmd.valid_for_s()));
  c.expect(st.step() == k, fmt::format("{}'s status for step {} says step {}", arm, k, st.step()));
  c.expect(st.stamp_ns() == FakeArmSim::stamp_of(k),
           fmt::format("{} step {}: status stamp_ns {} is not the state's", arm, k, st.stamp_ns()));
}

void answers_every_step(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.target("left", 11, {1.0, 1.0, 1.0});      // every joint's target CCW
  sim.target("right", 12, {-1.0, -1.0, -1.0});  // every joint's target CW
  const std::vector<ArmInput> arms{
      {"left", kZero3, {}}, {"right", kZero3, {}}, {"idle", {0.3, -0.2, 0.1}, {}}};
  std::uint64_t k = 0;
  require_targets_seen(run, sim, arms, {{"left", 11}, {"right", 12}}, k);
  for (std::uint64_t j = k + 1; j <= k + 10; ++j) {
    for (std::size_t a = 0; a < arms.size(); ++a) sim.step(arms[a], j, (j + a) % 2 == 0);
    for (const auto& a : arms) {
      const auto [cmd, st] = require_answer(run, sim, a.id, j);
      expect_well_formed(c, a.id, j, 3, cmd, st);
      if (a.id == "idle") {
        c.expect(
            st.state() == msg::ARM_IDLE,
            fmt::format("step {}: an arm without a target is {}, not ARM_IDLE", j, state_name(st.state())));
        c.expect(all_zero(cmd.motor_command()),
                 fmt::format("step {}: an arm without a target commands {}", j, show(cmd.motor_command())));
        continue;
      }
      const bool left = a.id == "left";
      for (std::size_t n = 0; n < cmd.motor_command().size(); ++n) {
        const double t = cmd.motor_command()[n];
        c.expect(left ? t > 0.0 : t < 0.0,
                 fmt::format("step {}: {}: joint {}'s target is {} and nothing is near, yet tau = {}", j,
                             a.id, n + 1, left ? "CCW (tau > 0)" : "CW (tau < 0)", t));
      }
      c.expect(st.state() == msg::ARM_MOVING,
               fmt::format("step {}: {} is {}, not ARM_MOVING", j, a.id, state_name(st.state())));
      c.expect(st.target_id() == (left ? 11u : 12u),
               fmt::format("step {}: {}'s status names target {}", j, a.id, st.target_id()));
      c.expect(std::abs(st.distance_to_target_rad() - 1.0) < 1e-9,
               fmt::format("step {}: {}: distance_to_target_rad = {}, max_j |theta_j - target_j| is 1", j,
                           a.id, st.distance_to_target_rad()));
    }
  }
  for (std::uint64_t j = k + 1; j <= k + 10; ++j) {
    for (const auto& a : arms) {
      const auto n = sim.commands_at(a.id, j).size();
      const auto m = sim.statuses_at(a.id, j).size();
      c.expect(n == 1u && m == 1u,
               fmt::format("{} step {} answered with {} command(s) and {} status(es)", a.id, j, n, m));
    }
  }
  const std::uint64_t at = k + 11;
  sim.step({"left", {1.005, 0.99, 1.0}, {}}, at);  // within the target's 0.02 rad
  const auto [cmd, st] = require_answer(run, sim, "left", at);
  c.expect(st.state() == msg::ARM_ARRIVED,
           fmt::format("0.01 rad from the target (tolerance 0.02 rad): {}, not "
                       "ARM_ARRIVED",
                       state_name(st.state())));
  c.expect(
      std::abs(st.distance_to_target_rad() - 0.01) < 1e-9,
      fmt::format("at the target: distance_to_target_rad = {}, expected 0.01", st.distance_to_target_rad()));
  c.note(fmt::format("steps {}..{} of three arms answered once each; left {} at step {}", k + 1, k + 10,
                     state_name(st.state()), at));
}

void waits_for_both_halves(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.target("solo", 1, {std::numbers::pi / 2, 0.0, 0.0});
  sim.step({"solo", kZero3, {}}, 0);
  require_answer(run, sim, "solo", 0);
  sim.state("solo", 1, kZero3);
  c.expect(!sim.command("solo", 1, 500ms).has_value(), "step 1 was answered before its LinkProximity came");
  sim.proximity("solo", 1, FakeArmSim::clear(3));
  c.expect(sim.command("solo", 1, kAnswer).has_value(), "step 1 not answered once both halves came");
  sim.proximity("solo", 2, FakeArmSim::clear(3));
  c.expect(!sim.command("solo", 2, 500ms).has_value(), "step 2 was answered before its ArmState came");
  sim.state("solo", 2, kZero3);
  c.expect(sim.command("solo", 2, kAnswer).has_value(), "step 2 not answered once both halves came");
}

void repeated_step_answered_again(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.target("solo", 1, {1.0, -1.0, 0.5});
  const ArmInput solo{"solo", kZero3, {}};
  std::uint64_t k = 0;
  require_targets_seen(run, sim, {solo}, {{"solo", 1}}, k);
  const auto [first, st] = require_answer(run, sim, "solo", k);
  sim.step(solo, k);
  eventually([&] { return sim.commands_at("solo", k).size() >= 2; }, kAnswer);
  const auto cmds = sim.commands_at("solo", k);
  c.require(cmds.size() >= 2, fmt::format("step {} sent again was not answered again within 10 s", k));
  c.expect(cmds[1].step() == k,
           fmt::format("the answer to step {} sent again says step {}", k, cmds[1].step()));
  c.expect(cmds[1].motor_command() == first.motor_command(),
           fmt::format("the answer to a repeated step ({}) differs from the first ({})",
                       show(cmds[1].motor_command()), show(first.motor_command())));
  c.note(fmt::format("step {} answered {} time(s) after {} sending(s)", k, cmds.size(), 2));
}

void close_obstacle_repels(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  // Link 3's target is CCW ("to the left") with an obstacle 0.02 m on its
  // left, and the mirror image: the obstacle wins over the target.
  sim.target("ccw", 1, {0.0, 0.0, 1.0});
  sim.target("cw", 2, {0.0, 0.0, -1.0});
  auto left_near = FakeArmSim::clear(3);
  left_near[2].left_detected(true);
  left_near[2].left_m(-0.02);
  auto right_near = FakeArmSim::clear(3);
  right_near[2].right_detected(true);
  right_near[2].right_m(0.02);
  std::uint64_t k = 0;
  require_targets_seen(run, sim, {{"ccw", kZero3, left_near}, {"cw", kZero3, right_near}},
                       {{"ccw", 1}, {"cw", 2}}, k);
  const auto [ccw, st1] = require_answer(run, sim, "ccw", k);
  const auto [cw, st2] = require_answer(run, sim, "cw", k);
  c.require(ccw.motor_command().size() == 3 && cw.motor_command().size() == 3, "not one command per joint");
  c.expect(ccw.motor_command()[2] < 0.0, fmt::format("an obstacle 0.02 m left of link 3 (its target CCW): "
                                                     "tau_3 = {} (must turn CW, < 0)",
                                                     ccw.motor_command()[2]));
  c.expect(cw.motor_command()[2] > 0.0, fmt::format("an obstacle 0.02 m right of link 3 (its target CW): "
                                                    "tau_3 = {} (must turn CCW, > 0)",
                                                    cw.motor_command()[2]));
  // The same arms with nothing near: towards the targets.
  ++k;
  sim.step({"ccw", kZero3, {}}, k);
  sim.step({"cw", kZero3, {}}, k);
  const auto [ccw_free, st3] = require_answer(run, sim, "ccw", k);
  const auto [cw_free, st4] = require_answer(run, sim, "cw", k);
  c.expect(ccw_free.motor_command().size() == 3 && ccw_free.motor_command()[2] > 0.0,
           fmt::format("nothing near, link 3's target CCW: tau = {}", show(ccw_free.motor_command())));
  c.expect(cw_free.motor_command().size() == 3 && cw_free.motor_command()[2] < 0.0,
           fmt::format("nothing near, link 3's target CW: tau = {}", show(cw_free.motor_command())));
  c.note(fmt::format("tau_3 near / free: {:.3f} / {:.3f} (left obstacle), {:.3f} / {:.3f} (right)",
                     ccw.motor_command()[2], ccw_free.motor_command().back(), cw.motor_command()[2],
                     cw_free.motor_command().back()));
}

// Steps arm "solo" (target {1, 1, 1}) until it is moving, two steps more,
// then sends nothing. The last step answered.
std::uint64_t move_then_fall_silent(ClauseRun& run, FakeArmSim& sim) {
  sim.target("solo", 1, {1.0, 1.0, 1.0});
  std::uint64_t k = 0;
  require_targets_seen(run, sim, {{"solo", kZero3, {}}}, {{"solo", 1}}, k);
  for (int i = 0; i < 2; ++i) {
    sim.step({"solo", kZero3, {}}, ++k);
    const auto [cmd, st] = require_answer(run, sim, "solo", k);
    run.check().require(
        st.state() == msg::ARM_MOVING,
        fmt::format("step {} before the silence: {}, not ARM_MOVING", k, state_name(st.state())));
  }
  return k;
}

void silent_inputs_stop(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  const std::uint64_t last = move_then_fall_silent(run, sim);
  const auto n_cmd = sim.commands_of("solo").size();
  const auto n_st = sim.statuses_of("solo").size();
  const auto t0 = std::chrono::steady_clock::now();
  // Only "solo" falls silent: a second arm is stepped every 0.1 s, so the
  // simulator is heard and no peer loss stands in for solo's own deadline.
  std::uint64_t other_k = 0;
  const auto feeding = [&](const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
    return eventually(
        [&] {
          sim.step({"other", kZero3, {}}, other_k++);
          if (condition()) return true;
          std::this_thread::sleep_for(100ms);
          return condition();
        },
        timeout);
  };
  const auto since_silence = [&] {
    const auto all = sim.commands_of("solo");
    return std::vector<msg::JointCommand>(all.begin() + static_cast<std::ptrdiff_t>(n_cmd), all.end());
  };
  const auto stopped_since = [&] {
    const auto all = sim.statuses_of("solo");
    for (std::size_t i = n_st; i < all.size(); ++i)
      if (all[i].state() == msg::ARM_STOPPED) return true;
    return false;
  };
  const bool stopped = feeding([&] { return !since_silence().empty() && stopped_since(); }, 5s);
  const auto took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.require(stopped,
            "inputs of arm solo silent (another arm's inputs go on): no JointCommand and ARM_STOPPED "
            "status within 5 s (input_deadline_s: 1 s)");
  // "Repeated every deadline while silent": a second one.
  c.expect(feeding([&] { return since_silence().size() >= 2; }, 5s),
           "inputs of arm solo silent: the zero command was not repeated within 5 s");
  const auto zeros = since_silence();
  for (const auto& z : zeros) {
    c.expect(all_zero(z.motor_command()) && z.motor_command().size() == 3,
             fmt::format("inputs silent, yet the command {}", show(z.motor_command())));
    c.expect(z.step() == last,
             fmt::format("the zero command says step {}, not the last step answered ({})", z.step(), last));
  }
  // Inputs back: control resumes.
  sim.step({"solo", kZero3, {}}, last + 1);
  const auto [cmd, st] = require_answer(run, sim, "solo", last + 1);
  c.expect(st.state() == msg::ARM_MOVING,
           fmt::format("inputs back: {}, not ARM_MOVING", state_name(st.state())));
  c.expect(cmd.motor_command().size() == 3 && !all_zero(cmd.motor_command()),
           "inputs back: still zero motion");
  c.note(fmt::format("zero motion and ARM_STOPPED {:.2f} s after the last input; {} zero command(s)", took,
                     zeros.size()));
}

void peer_loss_reported(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  const std::uint64_t last = move_then_fall_silent(run, sim);
  const auto t0 = std::chrono::steady_clock::now();
  const auto event = [&](msg::SafetyEventKind kind) -> std::optional<msg::SafetyEvent> {
    for (const auto& e : sim.safety_events())
      if (e.kind() == kind && e.subject() == "arm/solo") return e;
    return std::nullopt;
  };
  const bool silent = eventually([&] { return event(msg::SAFETY_PEER_SILENT).has_value(); }, 5s);
  const auto took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.require(
      silent,
      "the simulator silent: no SAFETY_PEER_SILENT for subject arm/solo on fzm/system/safety_event within "
      "5 s (--peer-timeout: 1.5 s)");
  const auto e = *event(msg::SAFETY_PEER_SILENT);
  c.expect(!e.source().to_string().empty(), "the SAFETY_PEER_SILENT event has no source");
  c.expect(!e.reason().to_string().empty(), "the SAFETY_PEER_SILENT event gives no reason");
  c.expect(e.since_s() > 0.0, fmt::format("the SAFETY_PEER_SILENT event's since_s = {}", e.since_s()));
  bool stopped = false;
  for (const auto& st : sim.statuses_of("solo")) stopped = stopped || st.state() == msg::ARM_STOPPED;
  c.expect(stopped, "the simulator silent: arm solo not reported ARM_STOPPED");
  sim.step({"solo", kZero3, {}}, last + 1);
  const auto [cmd, st] = require_answer(run, sim, "solo", last + 1);
  c.expect(st.state() == msg::ARM_MOVING,
           fmt::format("the simulator back: {}, not ARM_MOVING", state_name(st.state())));
  c.expect(eventually([&] { return event(msg::SAFETY_PEER_RESUMED).has_value(); }, kAnswer),
           "the simulator back: no SAFETY_PEER_RESUMED for arm/solo");
  c.note(fmt::format("SAFETY_PEER_SILENT from '{}' {:.2f} s after the last input: \"{}\"",
                     e.source().to_string(), took, e.reason().to_string()));
}

void misfit_arm_stopped(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  // "two": two joints; "short": three joints but two link scans.
  for (std::uint64_t k = 0; k < 3; ++k) {
    sim.step({"two", {0.0, 0.0}, {}}, k);
    sim.state("short", k, kZero3);
    sim.proximity("short", k, FakeArmSim::clear(2));
    for (const auto& [arm, joints] :
         std::vector<std::pair<std::string, std::size_t>>{{"two", 2}, {"short", 3}}) {
      const auto [cmd, st] = require_answer(run, sim, arm, k);
      c.expect(cmd.step() == k, fmt::format("{}: the command for step {} says step {}", arm, k, cmd.step()));
      c.expect(cmd.motor_command().size() == joints && all_zero(cmd.motor_command()),
               fmt::format("{} step {}: the arm does not fit, yet the command is {} ({} zeros expected)", arm,
                           k, show(cmd.motor_command()), joints));
      c.expect(st.state() == msg::ARM_STOPPED,
               fmt::format("{} step {}: the arm does not fit, yet {}", arm, k, state_name(st.state())));
    }
  }
}

void refuses_bad_targets(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.description("limited", {-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0});
  std::this_thread::sleep_for(500ms);  // its own topic: let it arrive before the target
  // One writer, in order: once "ok"'s target is in use, the others came.
  sim.target("short", 1, {1.0, 1.0});                                          // two joints of three
  sim.target("limited", 2, {1.5, 0.0, 0.0});                                   // outside its limits
  sim.target("nan", 3, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});  // not finite
  sim.target("ok", 4, {1.0, 1.0, 1.0});
  const std::vector<ArmInput> arms{
      {"short", kZero3, {}}, {"limited", kZero3, {}}, {"nan", kZero3, {}}, {"ok", kZero3, {}}};
  std::uint64_t k = 0;
  require_targets_seen(run, sim, arms, {{"ok", 4}}, k);
  ++k;
  for (const auto& a : arms) sim.step(a, k);
  const std::map<std::string, std::pair<std::uint32_t, std::string>> refused{
      {"short", {1, "two joints for a 3-joint arm"}},
      {"limited", {2, "joint 1 at 1.5 rad, its description's limit 1 rad"}},
      {"nan", {3, "a NaN joint"}}};
  for (const auto& [arm, why] : refused) {
    const auto [cmd, st] = require_answer(run, sim, arm, k);
    c.expect(
        st.target_id() != why.first && st.state() == msg::ARM_IDLE,
        fmt::format("{}: a target of {} was used ({}, target {}): it must be refused, the arm stays ARM_IDLE",
                    arm, why.second, state_name(st.state()), st.target_id()));
    c.expect(all_zero(cmd.motor_command()),
             fmt::format("{}: refused target, yet the command {}", arm, show(cmd.motor_command())));
  }
}

void non_finite_input_stops(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  sim.target("solo", 1, {1.0, 1.0, 1.0});
  std::uint64_t k = 0;
  require_targets_seen(run, sim, {{"solo", kZero3, {}}}, {{"solo", 1}}, k);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto nan_link = FakeArmSim::clear(3);
  nan_link[1].left_detected(true);
  nan_link[1].left_m(nan);
  const std::vector<std::pair<ArmInput, std::string>> bad{
      {{"solo", {nan, 0.0, 0.0}, {}}, "a NaN joint angle"}, {{"solo", kZero3, nan_link}, "a NaN distance"}};
  for (const auto& [input, what] : bad) {
    sim.step(input, ++k);
    const auto [cmd, st] = require_answer(run, sim, "solo", k);
    c.expect(
        cmd.motor_command().size() == 3 && all_zero(cmd.motor_command()),
        fmt::format("step {} with {}: the command {}, not zero motion", k, what, show(cmd.motor_command())));
    c.expect(st.state() == msg::ARM_STOPPED,
             fmt::format("step {} with {}: {}, not ARM_STOPPED", k, what, state_name(st.state())));
  }
  sim.step({"solo", kZero3, {}}, ++k);
  const auto [cmd, st] = require_answer(run, sim, "solo", k);
  c.expect(st.state() == msg::ARM_MOVING,
           fmt::format("the next finite step: {}, not ARM_MOVING", state_name(st.state())));
}

void serves_only_named_arms(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim, {"--arm", "a"});
  auto& c = run.check();
  for (std::uint64_t k = 0; k < 5; ++k) {
    // b's samples go first on the same writers, so the controller has seen
    // them when a's answer for the same step comes back.
    sim.step({"b", kZero3, {}}, k);
    sim.step({"a", kZero3, {}}, k);
    require_answer(run, sim, "a", k);
  }
  const auto n = sim.commands_of("b").size() + sim.statuses_of("b").size();
  c.expect(n == 0u, fmt::format("--arm a: {} command(s) or status(es) for arm b", n));
}

void exits_when_the_clock_ends(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim, {"--exit-on-clock-end"});
  sim.clock(0);
  sim.step({"solo", kZero3, {}}, 0);
  require_answer(run, sim, "solo", 0);
  sim.clock(1, false);
  run.require_exit(15s, "a clock with running = false (--exit-on-clock-end)");
}

void exits_when_the_simulator_is_lost(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim, {"--exit-on-clock-end", "--peer-timeout", "0.5", "--peer-exit-after", "1"});
  sim.step({"solo", kZero3, {}}, 0);
  require_answer(run, sim, "solo", 0);
  run.require_exit(10s, "1 s of the simulator's silence (--exit-on-clock-end --peer-exit-after 1)", 3);
}

void stops_on_sigterm(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  run.child().signal_group(SIGTERM);
  run.require_exit(5s, "SIGTERM");
}

void heartbeat(ClauseRun& run) {
  FakeArmSim sim(run.domain());
  start(run, sim);
  auto& c = run.check();
  eventually([&] { return !sim.heartbeat_names().empty(); }, 5s);
  const auto names = sim.heartbeat_names();
  c.expect(!names.empty(), "no fzm/system/heartbeat within 5 s (the contract: 2 Hz)");
  for (const auto& n : names) c.note("heartbeat from '" + n + "'");
}

void lockstep_waits_for_the_manifest(ClauseRun& run) {
  FakeArmSim sim(run.domain(), FakeArmSim::Protocol::kLockstep);
  start(run, sim);
  auto& c = run.check();
  const ArmInput solo{"solo", kZero3, {}};
  const auto target = sim.make_target("solo", 5, {1.0, 1.0, 1.0});  // stamped sim/0/1, not sent yet
  // Step 0's data before its clock: not answered.
  sim.state_origin("solo", 0);
  sim.step(solo, 0);
  c.expect(!sim.command("solo", 0, 300ms).has_value(), "a stamped step 0 was answered before Clock{0} came");
  // The clock names the target, which has not come: still not answered
  // while the step is re-sent every 0.25 s as fzm-sim does, and no
  // wall-clock stop either (1.5 s > input_deadline_s).
  sim.clock(0);
  const auto hold = std::chrono::steady_clock::now() + 1500ms;
  while (std::chrono::steady_clock::now() < hold) {
    c.expect(!sim.command("solo", 0, 250ms).has_value(),
             "step 0 was answered (or a stop sent) before the target its manifest names came");
    if (!sim.commands_of("solo").empty()) break;
    sim.step(solo, 0);
  }
  sim.write_target(target);
  auto [cmd, st] = require_answer(run, sim, "solo", 0);
  expect_well_formed(c, "solo", 0, 3, cmd, st);
  c.expect(st.target_id() == 5u && st.state() == msg::ARM_MOVING,
           fmt::format("step 0: the target its manifest names was not used ({}, target {})",
                       state_name(st.state()), st.target_id()));
  for (std::uint64_t k = 1; k < 10; ++k) {
    c.require(sim.lockstep_step(k, {solo}, kAnswer), fmt::format("step {}: no command within 10 s", k));
    std::tie(cmd, st) = require_answer(run, sim, "solo", k);
    expect_well_formed(c, "solo", k, 3, cmd, st);
    c.expect(st.state() == msg::ARM_MOVING && st.target_id() == 5u,
             fmt::format("step {}: {} with target {}", k, state_name(st.state()), st.target_id()));
    for (const auto& again : sim.commands_at("solo", k))
      c.expect(again.motor_command() == cmd.motor_command(),
               fmt::format("step {}: a repeated answer differs", k));
  }
  c.note("steps 1..9 played in lockstep after step 0");
}

void lockstep_resend_makes_up_a_lost_sample(ClauseRun& run) {
  FakeArmSim sim(run.domain(), FakeArmSim::Protocol::kLockstep);
  start(run, sim);
  auto& c = run.check();
  sim.target("solo", 2, {1.0, 1.0, 1.0});
  const ArmInput solo{"solo", kZero3, {}};
  c.require(sim.lockstep_step(0, {solo}, kAnswer), "step 0 not answered within 10 s");
  int resends = 0;
  c.require(sim.lockstep_step(1, {solo}, kAnswer, /*drop_first_proximity=*/true, &resends),
            "step 1 (its first proximity lost) not answered after the re-sends");
  c.expect(resends >= 1, "step 1 was answered without its proximity");
  const auto [cmd, st] = require_answer(run, sim, "solo", 1);
  c.expect(st.state() == msg::ARM_MOVING,
           fmt::format("step 1: {}, not ARM_MOVING (a lockstep step must not time out into a stop)",
                       state_name(st.state())));
  c.expect(st.target_id() == 2u, "step 1: the target is not used");
  c.expect(sim.lockstep_step(2, {solo}, kAnswer), "step 2 not answered");
  for (const auto& s : sim.statuses_of("solo"))
    c.expect(s.state() != msg::ARM_STOPPED, fmt::format("ARM_STOPPED at step {} in lockstep", s.step()));
  c.note(fmt::format("{} re-send(s) before step 1 was answered", resends));
}

}  // namespace

std::vector<Clause> arm_clauses() {
  return {
      {"steps.answered-once",
       "every step k of every arm is answered once (a JointCommand, one value in [-1, 1] per joint, and an "
       "ArmStatus, step == k, the state's stamp), whichever half comes first; a target CCW gives tau > 0, CW "
       "tau < 0, ARM_MOVING, distance_to_target_rad = max_j |dtheta_j|; within tolerance ARM_ARRIVED; no "
       "target: "
       "ARM_IDLE and zero motion",
       answers_every_step},
      {"steps.waits-for-both-halves",
       "a step is answered only once both its ArmState and its LinkProximity came", waits_for_both_halves},
      {"steps.repeat-answered-again",
       "a step the simulator sends again is answered again with the same command",
       repeated_step_answered_again},
      {"behaviour.obstacle-repels",
       "an obstacle close on one side of a link turns it away (tau of the other sign) even against its "
       "target",
       close_obstacle_repels},
      {"silence.inputs-stop",
       "no state or proximity of an arm for input_deadline_s (1 s): a zero JointCommand stamped with the "
       "last step "
       "answered "
       "and ARM_STOPPED, repeated while silent; the next input resumes control",
       silent_inputs_stop},
      {"silence.peer-loss",
       "nothing from the simulator for --peer-timeout (1.5 s): ARM_STOPPED and SAFETY_PEER_SILENT (subject "
       "arm/<id>, a reason); SAFETY_PEER_RESUMED when it is back",
       peer_loss_reported},
      {"input.misfit-arm",
       "an arm whose joint or link count does not fit: zero commands of its own size and ARM_STOPPED, every "
       "step",
       misfit_arm_stopped},
      {"input.refused-target",
       "a target of the wrong size, outside the described joint limits, or not finite is refused",
       refuses_bad_targets},
      {"input.non-finite", "a non-finite angle or distance: zero motion and ARM_STOPPED for that step",
       non_finite_input_stops},
      {"options.arm", "--arm ID serves only the arms named", serves_only_named_arms},
      {"exit.clock-end", "--exit-on-clock-end: the clock's running = false ends the process with status 0",
       exits_when_the_clock_ends},
      {"exit.peer-lost",
       "--exit-on-clock-end: the simulator silent for --peer-exit-after ends the process with status 3",
       exits_when_the_simulator_is_lost},
      {"exit.sigterm", "SIGTERM ends the process with status 0 within 5 s", stops_on_sigterm},
      {"heartbeat", "fzm/system/heartbeat at 2 Hz", heartbeat},
      {"lockstep.manifest",
       "lockstep: step k is answered once its Clock{k} and the target its manifest names have come; no "
       "wall-clock stop meanwhile",
       lockstep_waits_for_the_manifest},
      {"lockstep.resend", "lockstep: a sample lost is made up by the simulator's re-send; no wall-clock stop",
       lockstep_resend_makes_up_a_lost_sample},
  };
}

}  // namespace fzm::conform
