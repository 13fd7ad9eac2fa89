// The simulator's contract (docs/sim.md, "Time: lockstep and real time",
// "Lockstep protocol", "Ends and exit status", "Topic contract"), clause by
// clause. The kit plays the controllers (fake_controllers.hpp): a navigator
// answering every step of robot r1 and a lockstep participant `navigator`
// acknowledging it. Each clause writes a small scenario (docs/sim.md,
// "Files") to a directory of its own and starts the target with
// `--scenario FILE` and nothing else: everything the clause needs (step
// limit, timeouts, participants) is in the file. Checks are on the protocol,
// states and exit statuses, never on the project's numbers.
#include "fzm/conform/roles.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <spdlog/fmt/fmt.h>

#include "fzm/conform/fake_controllers.hpp"

namespace fzm::conform {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
using Ctl = FakeControllers;

constexpr auto kMatchTimeout = 30s;
constexpr auto kRunTimeout = 60s;

// The scenario a clause gives the simulator: a 6 m x 4 m hall (walls south,
// north and east, a door D in the east wall), robot r1 awaited by the
// barrier, participant `navigator` awaited unless `participants` is empty.
struct Scenario {
  double start_x = 0.0, start_y = 0.0;
  double goal_x = 3.0, goal_y = 0.0;  // 3 m from the start: never met unless moved
  double step_timeout_s = 10.0;
  int max_consecutive_timeouts = 25;
  double startup_timeout_s = 20.0;
  int step_limit = 20;
  bool participant = true;
  bool arm = false;  // and arm a1 (3 links from (2.5, 1), along +x), awaited too

  std::string yaml() const {
    return fmt::format(
        "# fzm conform simulator: written by the conformance kit\n"
        "name: conform\n"
        "world:\n"
        "  walls:\n"
        "    - {{id: south, from: [-1, -2], to: [5, -2]}}\n"
        "    - {{id: north, from: [-1, 2], to: [5, 2]}}\n"
        "    - {{id: east, from: [5, -2], to: [5, 2]}}\n"
        "  gateways:\n"
        "    - {{id: D, kind: door, centre: [5, 0], width_m: 1.0, wall: vertical}}\n"
        "  robots:\n"
        "    - {{id: r1, start: {{x: {}, y: {}}}, radius_m: 0.3, max_speed_mps: 0.5, max_accel_mps2: 1.0,\n"
        "       sensors: {{count: 8, max_range_m: 6}}}}\n"
        "{}"
        "clock: {{dt_s: 0.05, step_timeout_s: {}, max_consecutive_timeouts: {}, startup_timeout_s: {}}}\n"
        "end: {{step_limit: {}}}\n"
        "lockstep: {{robots: [r1]{}{}}}\n"
        "goals:\n"
        "  - {{robot: r1, position: [{}, {}], tolerance_m: 0.3}}\n",
        start_x, start_y,
        arm ? "  arms:\n"
              "    - {id: a1, base: {x: 2.5, y: 1.0}, links_m: [0.425, 0.375, 0.1], link_radius_m: 0.03,\n"
              "       scan_horizon_m: 0.25, max_joint_speed_dps: [60, 90, 120], motor_time_constant_s: 0,\n"
              "       start_deg: [0, 0, 0]}\n"
            : "",
        step_timeout_s, max_consecutive_timeouts, startup_timeout_s, step_limit, arm ? ", arms: [a1]" : "",
        participant ? ", participants: [navigator]" : "", goal_x, goal_y);
  }
};

// A directory of the clause's own for its scenario, removed afterwards.
class ScratchDir {
 public:
  explicit ScratchDir(int domain)
      : path_(fs::temp_directory_path() /
              fmt::format("fzm-conform-sim-{}-{}", static_cast<long>(::getpid()), domain)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto file = path_ / name;
    std::ofstream(file) << text;
    return file.string();
  }

 private:
  fs::path path_;
};

// Starts the target on `scenario` and, unless `match` is false, waits until
// it matches the controllers' topics.
void start(ClauseRun& run, Ctl& ctl, const ScratchDir& dir, const Scenario& scenario, bool match = true) {
  const auto file = dir.write("scenario.yaml", scenario.yaml());
  run.check().note("scenario: " + file);
  if (!match) {
    run.start({"--scenario", file});
    return;
  }
  // No settling time: the kit answers step 0 only once fzm-sim has matched
  // its readers too (Ctl), and fzm-sim re-sends each step until answered.
  run.start_and_match(
      {"--scenario", file}, [&ctl](std::chrono::milliseconds poll) { return ctl.wait_matched(poll); },
      [&ctl] { return ctl.endpoint_report(); }, kMatchTimeout, std::chrono::milliseconds(0));
}

void expect_code(ClauseRun& run, const process::ExitStatus& status, int code, const std::string& why) {
  run.check().expect(!status.signaled && status.code == code,
                     fmt::format("{}: {} (the contract: exit status {})", why, status.describe(), code));
}

const Ctl::ClockSeen* first_clock(const Ctl::Seen& seen, std::uint64_t k) {
  for (const auto& c : seen.clocks)
    if (c.clock.step() == k) return &c;
  return nullptr;
}

const Ctl::ClockSeen* final_clock(const Ctl::Seen& seen) {
  for (const auto& c : seen.clocks)
    if (!c.clock.running()) return &c;
  return nullptr;
}

// Waits for the clock with running = false, then up to 2 s for the final
// state of r1 that follows it.
bool wait_final_clock(Ctl& ctl, std::chrono::milliseconds timeout) {
  std::optional<std::uint64_t> last;
  const bool ended = ctl.wait_until(
      [&] {
        for (const auto& c : ctl.clocks_locked())
          if (!c.clock.running()) last = c.clock.step();
        return last.has_value();
      },
      timeout);
  if (ended) ctl.wait_until([&] { return ctl.states_locked("r1", *last) > 0; }, 2s);
  return ended;
}

void steps_published(ClauseRun& run) {
  Ctl ctl(run.domain(), {});
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 20;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  c.require(wait_final_clock(ctl, kRunTimeout), "no clock with running = false within 60 s of the start");
  const auto seen = ctl.snapshot();
  const auto* end = final_clock(seen);
  const std::uint64_t last = end->clock.step();
  c.expect(last == 20u, fmt::format("the last clock (running = false) is step {}, the step limit 20", last));
  for (std::uint64_t k = 0; k <= last; ++k) {
    const auto* clock = first_clock(seen, k);
    if (!c.expect(clock != nullptr, fmt::format("no Clock{{step = {}}}", k))) continue;
    const auto st = seen.states.find({"r1", k});
    if (!c.expect(st != seen.states.end(), fmt::format("no MobileState of r1 for step {}", k))) continue;
    const auto& origin = st->second.front().state.origin();
    c.expect(origin.writer() == "sim" && origin.step() == k && origin.seq() > 0,
             fmt::format("step {}: the state's origin is {}/{}/{}, expected sim/{}/seq", k,
                         origin.writer().to_string(), origin.step(), origin.seq(), k));
    for (const auto& copy : st->second)
      c.expect(copy.state.origin().seq() == origin.seq(),
               fmt::format("step {}: a re-sent state has another seq", k));
    if (k == last) break;  // the final state; no scan, no answer awaited
    c.expect(clock->clock.running(), fmt::format("Clock{{step = {}}} says running = false", k));
    c.expect(clock->clock.mode() == msg::CLOCK_MODE_LOCKSTEP,
             fmt::format("Clock{{step = {}}} not LOCKSTEP", k));
    c.expect(std::find(clock->clock.participants().begin(), clock->clock.participants().end(), "navigator") !=
                 clock->clock.participants().end(),
             fmt::format("Clock{{step = {}}} does not list participant 'navigator'", k));
    bool listed = false;
    for (const auto& m : clock->clock.manifest())
      listed = listed || (m.writer() == "sim" && m.topic() == "fzm/mobile/state" && m.key() == "r1" &&
                          m.seq() == origin.seq());
    c.expect(listed, fmt::format("Clock{{step = {}}}'s manifest does not name r1's state of step {} (seq {})",
                                 k, k, origin.seq()));
    c.expect(seen.scans.count({"r1", k}) > 0, fmt::format("no RangeScan of r1 for step {}", k));
    const auto answered = seen.answered.find({"r1", k});
    const auto* next = first_clock(seen, k + 1);
    if (answered != seen.answered.end() && next != nullptr)
      c.expect(next->at > answered->second,
               fmt::format("Clock{{step = {}}} came before step {} was answered", k + 1, k));
  }
  c.note(fmt::format("steps 0..{} published, each with its clock, manifest, state and scan", last));
}

void arm_steps_published(ClauseRun& run) {
  Ctl::Options o;
  o.arms = {"a1"};
  o.tau = 0.5;  // joint 1 turns CCW
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.arm = true;
  sc.step_limit = 20;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  c.require(wait_final_clock(ctl, kRunTimeout), "no clock with running = false within 60 s of the start");
  const std::uint64_t last = final_clock(ctl.snapshot())->clock.step();
  ctl.wait_until([&] { return ctl.arm_states_locked("a1", last) > 0; }, 2s);  // the final state
  const auto seen = ctl.snapshot();
  std::optional<double> first_joint, last_joint;
  for (std::uint64_t k = 0; k <= last; ++k) {
    const auto st = seen.arm_states.find({"a1", k});
    if (!c.expect(st != seen.arm_states.end(), fmt::format("no ArmState of a1 for step {}", k))) continue;
    const auto& s = st->second.front();
    c.expect(s.origin().writer() == "sim" && s.origin().step() == k,
             fmt::format("step {}: the arm state's origin is {}/{}/{}, expected sim/{}/seq", k,
                         s.origin().writer().to_string(), s.origin().step(), s.origin().seq(), k));
    if (!c.expect(s.joint_position_rad().size() == 3u,
                  fmt::format("step {}: {} joint positions for 3 links", k, s.joint_position_rad().size())))
      continue;
    if (!first_joint) first_joint = s.joint_position_rad()[0];
    last_joint = s.joint_position_rad()[0];
    if (k == last) break;
    const auto prox = seen.proximities.find({"a1", k});
    if (c.expect(prox != seen.proximities.end(), fmt::format("no LinkProximity of a1 for step {}", k)))
      c.expect(prox->second.front().links().size() == 3u,
               fmt::format("step {}: LinkProximity has {} links, the arm 3", k,
                           prox->second.front().links().size()));
    const auto answered = seen.arm_answered.find({"a1", k});
    const auto* next = first_clock(seen, k + 1);
    if (answered != seen.arm_answered.end() && next != nullptr)
      c.expect(next->at > answered->second,
               fmt::format("Clock{{step = {}}} came before a1's JointCommand for step {}", k + 1, k));
  }
  c.require(first_joint && last_joint, "no joint positions of a1");
  c.expect(*last_joint > *first_joint,
           fmt::format("τ = +0.5 on joint 1 for {} steps: joint 1 went from {} to {} rad (CCW positive)",
                       last, *first_joint, *last_joint));
  c.note(fmt::format("a1's joint 1 from {:.4f} to {:.4f} rad over steps 0..{}", *first_joint, *last_joint,
                     last));
}

void description_and_goal(ClauseRun& run) {
  Ctl::Options o;
  o.hold_at = 1;  // the latched samples reach a late-matched reader while the simulator lives
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 3;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  ctl.wait_until([&] { return ctl.latched_locked(); }, 10s);
  ctl.release();
  c.require(wait_final_clock(ctl, kRunTimeout), "no clock with running = false within 60 s of the start");
  const auto seen = ctl.snapshot();
  const msg::RobotDescription* d = nullptr;
  for (const auto& [desc, at] : seen.descriptions)
    if (desc.kind() == msg::ROBOT_MOBILE && desc.id() == "r1") d = &desc;
  if (c.expect(d != nullptr, "no fzm/sim/robot_description of kind ROBOT_MOBILE for r1")) {
    const auto& m = d->mobile();
    c.expect(
        m.footprint_radius_m() == 0.3 && m.max_speed_mps() == 0.5 && m.max_accel_mps2() == 1.0,
        fmt::format("r1's description: radius {}, max speed {}, accel {}; the world file says 0.3, 0.5, 1.0",
                    m.footprint_radius_m(), m.max_speed_mps(), m.max_accel_mps2()));
    c.expect(
        m.sensors().beam_count() == 8u && m.sensors().max_range_m() == 6.0 &&
            m.sensors().ring_radius_m() == 0.3,
        fmt::format("r1's sensors: {} beams, max range {}, ring {}; the world file says 8, 6, 0.3 (resolved)",
                    m.sensors().beam_count(), m.sensors().max_range_m(), m.sensors().ring_radius_m()));
  }
  const msg::LocalGoal* g = nullptr;
  for (const auto& [goal, at] : seen.goals)
    if (goal.robot_id() == "r1") g = &goal;
  c.require(g != nullptr, "no fzm/nav/local_goal for r1 (the scenario's goal)");
  c.expect(g->goal_id() == 1u && g->active() && g->position().x_m() == 3.0 && g->position().y_m() == 0.0 &&
               g->tolerance_m() == 0.3,
           fmt::format(
               "r1's goal: id {}, active {}, at ({}, {}), tolerance {}; the scenario says 1, true, (3, 0), "
               "0.3",
               g->goal_id(), g->active(), g->position().x_m(), g->position().y_m(), g->tolerance_m()));
  c.expect(g->origin().writer() == "sim" && g->origin().step() == 0 && g->origin().seq() > 0,
           fmt::format("the goal's origin is {}/{}/{}, expected sim/0/seq", g->origin().writer().to_string(),
                       g->origin().step(), g->origin().seq()));
  const auto* clock0 = first_clock(seen, 0);
  c.require(clock0 != nullptr, "no Clock{step = 0}");
  bool listed = false;
  for (const auto& m : clock0->clock.manifest())
    listed = listed || (m.writer() == "sim" && m.topic() == "fzm/nav/local_goal" && m.key() == "r1" &&
                        m.seq() == g->origin().seq());
  c.expect(listed, "Clock{step = 0}'s manifest does not name the goal");
  c.note(fmt::format("{} description(s), {} goal sample(s)", seen.descriptions.size(), seen.goals.size()));
}

// Step 3 answered, its ack (or its whole answer) held for 1.5 s.
void barrier_holds(ClauseRun& run, bool only_ack) {
  Ctl::Options o;
  o.hold_at = 3;
  o.hold_only_ack = only_ack;
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 8;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  c.require(ctl.wait_until([&] { return ctl.states_locked("r1", 3) > 0; }, kRunTimeout),
            "no state of r1 for step 3 within 60 s");
  if (only_ack)
    c.require(ctl.wait_until([&] { return ctl.answered_locked("r1", 3); }, 10s), "step 3 was never answered");
  std::size_t copies_before = 0;
  ctl.wait_until([&] { return (copies_before = ctl.states_locked("r1", 3)) > 0; }, 1s);
  const bool advanced = ctl.wait_until([&] { return ctl.clock_seen_locked(4); }, 1500ms);
  const auto seen = ctl.snapshot();
  const auto& copies = seen.states.at({"r1", 3});
  if (only_ack) {
    c.expect(!advanced,
             "Clock{step = 4} came while step 3's command was in and its StepAck from the awaited "
             "participant 'navigator' was not");
  } else {
    c.expect(!advanced, "Clock{step = 4} came while step 3 was not answered");
    const auto resent = copies.size() - copies_before;
    c.expect(
        resent >= 3 && resent <= 12,
        fmt::format("{} copies of step 3's state in 1.5 s without an answer; the contract: one every 0.25 s",
                    resent));
    for (const auto& s : copies)
      c.expect(s.state.origin().seq() == copies.front().state.origin().seq(),
               "a re-sent state has another origin seq");
    c.note(fmt::format("step 3's state re-sent {} time(s) in 1.5 s", resent));
  }
  ctl.release();
  c.expect(ctl.wait_until([&] { return ctl.clock_seen_locked(4); }, 10s),
           "no Clock{step = 4} within 10 s of step 3's answer");
}

void barrier_waits_for_ack(ClauseRun& run) {
  barrier_holds(run, true);
}
void barrier_resends(ClauseRun& run) {
  barrier_holds(run, false);
}

void silent_controller_times_out(ClauseRun& run) {
  Ctl::Options o;
  o.silent_from = 5;
  o.delta_speed = 0.02;  // moving when it falls silent
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_timeout_s = 0.3;
  sc.max_consecutive_timeouts = 4;
  sc.step_limit = 1000;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  const auto status = run.require_end(30s, "its controller fell silent at step 5");
  expect_code(run, status, 6, "4 lockstep timeouts in a row (max_consecutive_timeouts 4)");
  std::this_thread::sleep_for(200ms);  // the last events in flight
  const auto seen = ctl.snapshot();
  std::uint64_t last = 0;
  for (const auto& clock : seen.clocks) last = std::max(last, clock.clock.step());
  c.expect(
      last >= 8 && last <= 9,
      fmt::format("the last clock is step {}; silent from step 5, 4 timeouts allowed: step 8 (or 9, the end)",
                  last));
  for (std::uint64_t k = 5; k < 8; ++k) {
    const auto st = seen.states.find({"r1", k});
    const auto* next = first_clock(seen, k + 1);
    if (st == seen.states.end() || next == nullptr) continue;
    const auto waited =
        std::chrono::duration_cast<std::chrono::milliseconds>(next->at - st->second.front().at);
    c.expect(waited >= 200ms && waited <= 2500ms,
             fmt::format("step {} unanswered: the next clock came {} ms after its state (step_timeout_s 0.3)",
                         k, waited.count()));
  }
  c.expect(final_clock(seen) != nullptr, "no clock with running = false before the exit");
  const msg::SafetyEvent* timeout = nullptr;
  for (const auto& e : seen.safety_events)
    if (e.kind() == msg::SAFETY_COMMAND_TIMEOUT && e.subject() == "robot/r1" && !timeout) timeout = &e;
  c.require(
      timeout != nullptr,
      "no SafetyEvent SAFETY_COMMAND_TIMEOUT for robot/r1 on fzm/system/safety_event after the silence");
  c.expect(timeout->step() > 5 && timeout->step() <= last,
           fmt::format("the timeout event's step is {}: the first state showing it follows step 5",
                       timeout->step()));
  c.note(fmt::format("safety event from '{}': {} (step {}, speed {})", timeout->source().to_string(),
                     timeout->reason().to_string(), timeout->step(), timeout->speed()));
}

void no_controller_ends(ClauseRun& run) {
  Ctl::Options o;
  o.controller = false;
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.startup_timeout_s = 1.0;
  start(run, ctl, dir, sc, /*match=*/false);
  const auto status = run.require_end(30s, "no controller came (startup_timeout_s 1)");
  expect_code(run, status, 6, "no controller at start");
  const auto seen = ctl.snapshot();
  for (const auto& clock : seen.clocks)
    run.check().expect(clock.clock.step() == 0,
                       fmt::format("Clock{{step = {}}} without a controller", clock.clock.step()));
}

void refused_commands_counted(ClauseRun& run) {
  Ctl::Options o;
  o.bad_at = 3;
  o.delta_speed = 0.01;
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 8;
  sc.step_timeout_s = 2.0;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  c.require(wait_final_clock(ctl, kRunTimeout), "no clock with running = false within 60 s of the start");
  const auto seen = ctl.snapshot();
  const auto last = final_clock(seen)->clock.step();
  for (std::uint64_t k = 0; k <= last; ++k) {
    const auto st = seen.states.find({"r1", k});
    if (!c.expect(st != seen.states.end(), fmt::format("no state of r1 for step {}", k))) continue;
    const auto refused = st->second.back().state.refused_commands();
    if (k <= 3)
      c.expect(refused == 0u,
               fmt::format("step {}: refused_commands = {} before any bad command", k, refused));
    else
      c.expect(refused == 1u,
               fmt::format("step {}: refused_commands = {} after one NaN command (step 3)", k, refused));
  }
  c.note(fmt::format("a NaN delta_heading at step 3; states 0..{} read", last));
}

void collision_events(ClauseRun& run) {
  Ctl::Options o;
  o.delta_speed = 0.05;  // up to 0.5 m/s: the 0.5 m to the east wall closes in about 20 steps
  Ctl ctl(run.domain(), o);
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.start_x = 4.2;
  sc.start_y = 1.0;
  sc.goal_x = 0.0;
  sc.step_limit = 60;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  c.require(wait_final_clock(ctl, kRunTimeout), "no clock with running = false within 60 s of the start");
  std::this_thread::sleep_for(200ms);
  const auto seen = ctl.snapshot();
  c.require(!seen.collisions.empty(), "no CollisionEvent on fzm/sim/collision: r1 drove into the east wall");
  const auto& e = seen.collisions.front();
  const auto a = e.body_a(), b = e.body_b();
  const bool robot_and_wall =
      (a == "robot/r1" && b.rfind("wall/east", 0) == 0) || (b == "robot/r1" && a.rfind("wall/east", 0) == 0);
  c.expect(robot_and_wall,
           fmt::format("the collision is between '{}' and '{}', expected robot/r1 and wall/east", a, b));
  c.expect(e.total_count() == 1u, fmt::format("the first event's total_count is {}", e.total_count()));
  c.expect(seen.collisions.size() == 1u,
           fmt::format("{} collision events for one contact (one per new contact)", seen.collisions.size()));
  const auto st = seen.states.find({"r1", final_clock(seen)->clock.step()});
  if (c.expect(st != seen.states.end(), "no final state of r1"))
    c.expect(st->second.back().state.collisions() == 1u,
             fmt::format("the final state counts {} collisions", st->second.back().state.collisions()));
  c.note(fmt::format("collision at step {}: {} / {}", e.step(), a, b));
}

void exits_at_the_step_limit(ClauseRun& run) {
  Ctl ctl(run.domain(), {});
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 5;
  start(run, ctl, dir, sc);
  const auto status = run.require_end(kRunTimeout, "the start (step_limit 5)");
  expect_code(run, status, 3, "end.step_limit reached");
  std::this_thread::sleep_for(100ms);
  const auto seen = ctl.snapshot();
  const auto* end = final_clock(seen);
  if (run.check().expect(end != nullptr, "no clock with running = false before the exit"))
    run.check().expect(end->clock.step() == 5u,
                       fmt::format("the last clock is step {}, expected 5", end->clock.step()));
}

void exits_when_goals_are_met(ClauseRun& run) {
  Ctl ctl(run.domain(), {});
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.goal_x = 0.1;  // within the 0.3 m tolerance of the start
  sc.step_limit = 1000;
  start(run, ctl, dir, sc);
  const auto status = run.require_end(kRunTimeout, "the start (the goal is met where r1 stands)");
  expect_code(run, status, 0, "every scenario goal met");
  std::this_thread::sleep_for(100ms);
  run.check().expect(final_clock(ctl.snapshot()) != nullptr, "no clock with running = false before the exit");
}

void stops_on_sigterm(ClauseRun& run) {
  Ctl ctl(run.domain(), {});
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 1000000;
  start(run, ctl, dir, sc);
  run.check().require(ctl.wait_until([&] { return ctl.clock_seen_locked(5); }, kRunTimeout),
                      "no Clock{step = 5} within 60 s");
  run.child().signal_group(SIGTERM);
  const auto status = run.require_end(5s, "SIGTERM");
  expect_code(run, status, 5, "SIGTERM (interrupted)");
}

void heartbeat(ClauseRun& run) {
  Ctl ctl(run.domain(), {});
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 1000000;
  start(run, ctl, dir, sc);
  const bool heard = ctl.wait_until([&] { return !ctl.heartbeats_locked().empty(); }, 5s);
  run.check().expect(heard, "no fzm/system/heartbeat within 5 s (the contract: 2 Hz)");
  for (const auto& n : ctl.snapshot().heartbeats) run.check().note("heartbeat from '" + n + "'");
}

void bad_scenario_refused(ClauseRun& run) {
  ScratchDir dir(run.domain());
  const auto file =
      dir.write("bad.yaml", "world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, wheels: 3}\n");
  run.check().note("scenario: " + file + " (an unknown key)");
  run.start({"--scenario", file});
  const auto status = run.require_end(20s, "the start with a bad scenario");
  expect_code(run, status, 2, "a scenario with an unknown key (bad_config)");
}

void world_commands_applied(ClauseRun& run) {
  Ctl ctl(run.domain(), {});
  ScratchDir dir(run.domain());
  Scenario sc;
  sc.step_limit = 1000000;
  start(run, ctl, dir, sc);
  auto& c = run.check();
  c.require(ctl.wait_world_command_matched(kMatchTimeout), "fzm/sim/world_command not matched within 30 s");
  std::this_thread::sleep_for(1s);  // a reader of another implementation may learn the writer late
  msg::WorldCommand close;
  close.command_id(1);
  close.kind(msg::WORLD_CLOSE_GATEWAY);
  close.target_id("D");
  ctl.world_command(close);
  msg::WorldCommand add;
  add.command_id(2);
  add.kind(msg::WORLD_ADD_OBSTACLE);
  add.body().id("crate");
  add.body().shape(msg::SHAPE_BOX);
  add.body().size_x_m(0.4);
  add.body().size_y_m(0.4);
  add.body().height_m(0.5);
  add.body().pose().x_m(3.0);
  add.body().pose().y_m(1.0);
  ctl.world_command(add);
  bool closed = false, crate = false;
  ctl.wait_until(
      [&] {
        for (const auto& w : ctl.worlds_locked()) {
          for (const auto& g : w.gateways()) closed = closed || (g.id() == "D" && !g.open());
          for (const auto& ob : w.obstacles()) crate = crate || ob.id() == "obstacle/crate";
        }
        return closed && crate;
      },
      20s);
  c.expect(closed, "WORLD_CLOSE_GATEWAY D: no fzm/sim/world with gateway D closed within 20 s");
  c.expect(crate, "WORLD_ADD_OBSTACLE crate: no fzm/sim/world with obstacle/crate within 20 s");
}

}  // namespace

std::vector<Clause> simulator_clauses() {
  return {
      {"steps.published",
       "lockstep: Clock{k} (running, the participants, a manifest naming step k's states), MobileState{k} "
       "(origin sim/k) and RangeScan{k} per robot each step; k + 1 only after step k is answered; the last "
       "clock running = false with the final state",
       steps_published},
      {"steps.arm",
       "lockstep, an arm: ArmState{k} (origin sim/k) and LinkProximity{k} (one entry per link) each step; k "
       "+ 1 "
       "only after the arm's JointCommand{k}; a positive motor command turns the joint CCW",
       arm_steps_published},
      {"startup.description-goal",
       "at start: a RobotDescription per robot as the world file says; the scenario's goal on "
       "fzm/nav/local_goal (goal_id 1, stamped sim/0), named by Clock{0}'s manifest",
       description_and_goal},
      {"barrier.ack", "the step does not advance until every awaited participant's StepAck for it has come",
       barrier_waits_for_ack},
      {"barrier.resend",
       "while a step is unanswered its states are re-sent every 0.25 s, each with its origin seq; an answer "
       "lets it advance",
       barrier_resends},
      {"silence.step-timeout",
       "a silent controller: each step times out after step_timeout_s, the robot's command is timed out "
       "(SafetyEvent SAFETY_COMMAND_TIMEOUT), and max_consecutive_timeouts in a row end the run with exit "
       "status 6",
       silent_controller_times_out},
      {"silence.no-controller", "no controller within startup_timeout_s: exit status 6, no step after 0",
       no_controller_ends},
      {"commands.refused",
       "a NaN command is refused, not integrated, and counted once in MobileState.refused_commands",
       refused_commands_counted},
      {"events.collision",
       "a robot driving into a wall: one CollisionEvent per new contact (bodies robot/<id>, wall/<id>), "
       "counted in MobileState.collisions",
       collision_events},
      {"world.commands",
       "fzm/sim/world_command: a gateway closed and an obstacle added show on fzm/sim/world",
       world_commands_applied},
      {"exit.step-limit",
       "end.step_limit steps done: a last clock running = false at that step, exit status 3",
       exits_at_the_step_limit},
      {"exit.goals-met", "every scenario goal met: a last clock running = false, exit status 0",
       exits_when_goals_are_met},
      {"exit.sigterm", "SIGTERM ends the process within 5 s with exit status 5 (interrupted)",
       stops_on_sigterm},
      {"exit.bad-scenario", "a scenario the format refuses (an unknown key): exit status 2 (bad_config)",
       bad_scenario_refused},
      {"heartbeat", "fzm/system/heartbeat at 2 Hz: one within 5 s", heartbeat},
  };
}

}  // namespace fzm::conform
