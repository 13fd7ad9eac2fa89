// fzm-planner as a process, over DDS, against its contract (docs/planner.md,
// "Topics"): the test plays the simulator and the navigator (FakeRobots).
// FZM_PLANNER_BIN runs the same tests against a replacement.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include "fake_robots.hpp"
#include "fzm/process/child.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::planner {
namespace {

using namespace std::chrono_literals;
using fzm::testing::command_for;
using testing::FakeRobots;
using ::testing::HasSubstr;

const std::string kMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

std::vector<std::string> names(const msg::Plan& p) {
  std::vector<std::string> out;
  for (const auto& s : p.steps()) {
    static const char* const kVerb[] = {"follow-corridor", "traverse-junction", "traverse-room",
                                        "get-close-to", "cross"};
    out.push_back(std::string(kVerb[static_cast<int>(s.action())]) + " " + s.object_id());
  }
  return out;
}

const std::vector<std::string> kExp3 = {
    "traverse-room R1", "get-close-to D1", "cross D1",         "traverse-junction J1", "follow-corridor C2",
    "get-close-to D7",  "cross D7",        "traverse-room R4", "get-close-to bookcase"};

struct PlannerDds : ::testing::Test {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  FakeRobots fake{domain.id()};

  void start(std::vector<std::string> extra = {}, const std::string& name = "planner") {
    std::vector<std::string> args{"--map", kMap};
    args.insert(args.end(), extra.begin(), extra.end());
    procs.start(name, command_for("fzm-planner", args));
  }
  void ready() { ASSERT_TRUE(fake.wait_matched(30s)) << "the planner did not match the contract's topics"; }
};

TEST_F(PlannerDds, Experiment3PlanStepsAndArrival) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();  // a pose before the request
  fake.request("r1", 1, "R4/bookcase");
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_EQ(last->request_id(), 1u);
  EXPECT_DOUBLE_EQ(last->progress(), 1.0);
  EXPECT_EQ(last->replans(), 0u);
  EXPECT_EQ(last->current_sector(), "R4");
  const auto pose = fake.pose("r1");
  EXPECT_LE(std::hypot(pose.x - 24.6, pose.y - 13.0), 0.4);  // fzm-planner's --goal-tolerance

  std::lock_guard lock(fake.mutex);
  ASSERT_EQ(fake.plans["r1"].size(), 1u);
  const auto& plan = fake.plans["r1"].front();
  EXPECT_EQ(names(plan), kExp3);
  EXPECT_EQ(plan.revision(), 1u);
  EXPECT_NEAR(plan.total_cost_m(), 26.2, 0.05);
  // Every step reported active and then done, in order.
  std::vector<std::uint32_t> done;
  for (const auto& s : fake.steps["r1"]) {
    if (s.state() == msg::STEP_DONE) done.push_back(s.step_index());
    EXPECT_NE(s.state(), msg::STEP_BLOCKED);
  }
  EXPECT_EQ(done, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
  // Goals have increasing ids; only the last stops at its goal.
  const auto& goals = fake.goals["r1"];
  ASSERT_GT(goals.size(), 10u);
  for (std::size_t i = 1; i < goals.size(); ++i) EXPECT_GT(goals[i].goal_id(), goals[i - 1].goal_id());
  for (std::size_t i = 0; i + 1 < goals.size(); ++i) EXPECT_FALSE(goals[i].stop_at_goal());
  EXPECT_TRUE(goals.back().stop_at_goal());
  EXPECT_NEAR(goals.back().position().x_m(), 24.6, 1e-9);
  ASSERT_TRUE(fake.map.has_value());
  EXPECT_EQ(fake.map->sectors().size(), 7u);
  EXPECT_EQ(fake.map->gateways().size(), 9u);
}

// D7 closes on the world topic while the robot is in C2: blocked, replanned
// through D5, R3, D6 and arrived.
TEST_F(PlannerDds, ClosedDoorReplansAndArrivesByAnotherRoute) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  bool closed = false;
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); },
                       [&] {
                         if (!closed && fake.pose("r1").x > 10.0) {
                           closed = true;
                           fake.set_gateway("D7", false);
                         }
                       },
                       60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_EQ(last->replans(), 1u);
  std::lock_guard lock(fake.mutex);
  ASSERT_EQ(fake.plans["r1"].size(), 2u);
  const auto& replan = fake.plans["r1"].back();
  EXPECT_EQ(replan.revision(), 2u);
  EXPECT_THAT(names(replan), ::testing::ElementsAre("follow-corridor C2", "get-close-to D5", "cross D5",
                                                    "traverse-room R3", "get-close-to D6", "cross D6",
                                                    "traverse-room R4", "get-close-to bookcase"));
  EXPECT_THAT(std::vector<std::string>(replan.blocked_gateways().begin(), replan.blocked_gateways().end()),
              ::testing::Contains("D7"));
  bool blocked = false;
  for (const auto& s : fake.steps["r1"]) {
    if (s.state() != msg::STEP_BLOCKED) continue;
    blocked = true;
    EXPECT_EQ(s.blocked_gateway(), "D7");
    EXPECT_EQ(s.sector(), "C2");
    EXPECT_EQ(s.revision(), 1u);
  }
  EXPECT_TRUE(blocked);
  // The robot never went through the closed D7 (centre (20, 8)).
  for (const auto& [x, y] : fake.path["r1"])
    EXPECT_FALSE(std::abs(x - 20.0) < 0.4 && std::abs(y - 8.0) < 1.0);
}

TEST_F(PlannerDds, TwoRobotsToDifferentGoalsAtOnce) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  fake.add_robot("r2", 7.0, 1.0, 1.5707963);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  fake.request("r2", 1, "R2/desk");
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1") && fake.ended("r2"); }, [] {}, 60s));
  EXPECT_EQ(fake.last_status("r1")->state(), msg::MISSION_ARRIVED) << fake.last_status("r1")->reason();
  EXPECT_EQ(fake.last_status("r2")->state(), msg::MISSION_ARRIVED) << fake.last_status("r2")->reason();
  EXPECT_LE(std::hypot(fake.pose("r2").x - 12.0, fake.pose("r2").y - 12.9), 0.4);
  std::lock_guard lock(fake.mutex);
  EXPECT_EQ(
      names(fake.plans["r2"].front()),
      (std::vector<std::string>{"follow-corridor C1", "traverse-junction J1", "follow-corridor C2",
                                "get-close-to D4", "cross D4", "traverse-room R2", "get-close-to desk"}));
}

// The two levels as two processes: each can be replaced alone.
TEST_F(PlannerDds, LevelsRunAsSeparateProcesses) {
  start({"--level", "topological"}, "topological");
  start({"--level", "geometric"}, "geometric");
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "C1/c1_goal");
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_LE(std::hypot(fake.pose("r1").x - 7.0, fake.pose("r1").y - 2.5), 0.4);
}

TEST_F(PlannerDds, UnknownPlaceFailsWithTheReason) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 4, "R2/sofa");
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 20s));
  const auto last = fake.last_status("r1");
  EXPECT_EQ(last->state(), msg::MISSION_FAILED);
  EXPECT_EQ(last->request_id(), 4u);
  EXPECT_THAT(last->reason(), HasSubstr("sofa"));
}

TEST_F(PlannerDds, CancelStopsTheRobot) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  ASSERT_TRUE(fake.run([&] { return fake.pose("r1").y < 10.5; }, [] {}, 30s));
  fake.request("r1", 2, "", true);
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 20s));
  EXPECT_EQ(fake.last_status("r1")->state(), msg::MISSION_CANCELLED);
  std::lock_guard lock(fake.mutex);
  EXPECT_FALSE(fake.goals["r1"].back().active());
}

// `fzm goal` against the planner: prints the plan and the progress, exit 0 on arrival.
TEST_F(PlannerDds, FzmGoalFollowsTheMissionToArrival) {
  start();
  fake.add_robot("r1", 7.0, 1.0, 1.5707963);
  ready();
  fake.tick();
  auto& goal = procs.start("goal", command_for("fzm", {"goal", "r1", "R2/desk", "--timeout", "60"}), {},
                           process::Output::kPipe);
  std::string output;
  std::optional<process::ExitStatus> status;
  ASSERT_TRUE(fake.run(
      [&] {
        pollfd p{goal.stdout_fd(), POLLIN, 0};
        while (::poll(&p, 1, 0) > 0 && (p.revents & POLLIN)) {
          char buf[4096];
          const ssize_t n = ::read(goal.stdout_fd(), buf, sizeof buf);
          if (n <= 0) break;
          output.append(buf, static_cast<std::size_t>(n));
        }
        status = goal.poll();
        return status.has_value();
      },
      [] {}, 90s));
  EXPECT_EQ(status->shell_code(), 0) << output;
  EXPECT_THAT(output, HasSubstr("cross D4"));
  EXPECT_THAT(output, HasSubstr("get-close-to desk"));
  EXPECT_THAT(output, HasSubstr("arrived"));
}

// Asked to, the planner ends with the run: a clock saying running = false
// stops it with status 0; without the flag it keeps serving.
TEST_F(PlannerDds, ExitsWhenTheClockEndsIfAsked) {
  start({"--exit-on-clock-end"});
  start({}, "stays");
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  dds::Writer<msg::Clock> clock(fake.participant(), dds::topics::kClock);
  ASSERT_TRUE(clock.wait_for_matched(2, 30s));
  msg::Clock c;
  c.step(3);
  c.dt_s(0.05);
  c.running(false);
  clock.write(c);
  const auto status = procs.get("planner").wait_for(10s);
  ASSERT_TRUE(status) << "fzm-planner --exit-on-clock-end did not exit when the clock ended";
  EXPECT_EQ(status->shell_code(), 0) << status->describe();
  EXPECT_TRUE(procs.get("stays").running());
}

// ---- Issue 15: restarts and silence ----------------------------------------

// The d6b2bc5 failure without the launcher: the topological level killed with
// the robot in C2 and started again. The new instance plans under a greater
// epoch; the surviving geometric level takes that plan, and the older
// instance's step reports (still held by the geometric level's writer) are
// not taken for the new mission's: it arrives at the bookcase, not in C2.
TEST_F(PlannerDds, RestartedTopologicalLevelNeverArrivesFalsely) {
  start({"--level", "topological"}, "topological");
  start({"--level", "geometric"}, "geometric");
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  ASSERT_TRUE(fake.run([&] { return fake.pose("r1").x > 11.0; }, [] {}, 60s));
  const auto first = fake.last_status("r1");
  ASSERT_TRUE(first);
  ASSERT_EQ(::kill(procs.get("topological").pid(), SIGKILL), 0);
  ASSERT_TRUE(procs.get("topological").wait_for(10s));
  start({"--level", "topological"}, "topological-2");
  // Slowly (0.5 m/s) while the new instance discovers the others.
  auto new_plan = [&] {
    std::lock_guard lock(fake.mutex);
    for (const auto& p : fake.plans["r1"])
      if (p.epoch() > first->epoch()) return true;
    return false;
  };
  ASSERT_TRUE(fake.run(
      new_plan, [] {}, 30s, 20ms))
      << "no plan from the restarted topological level";
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_GT(last->epoch(), first->epoch());
  EXPECT_LE(std::hypot(fake.pose("r1").x - 24.6, fake.pose("r1").y - 13.0), 0.5)
      << "arrived " << std::hypot(fake.pose("r1").x - 24.6, fake.pose("r1").y - 13.0)
      << " m from the bookcase";
}

// The geometric level killed with the robot in C2 and started again: it
// resumes the latched plan at the step the robot is in (follow-corridor C2,
// step 4), not at traverse-room R1.
TEST_F(PlannerDds, RestartedGeometricLevelResumesWhereTheRobotIs) {
  start({"--level", "topological"}, "topological");
  start({"--level", "geometric"}, "geometric");
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  ASSERT_TRUE(fake.run([&] { return fake.pose("r1").x > 11.0; }, [] {}, 60s));
  ASSERT_EQ(::kill(procs.get("geometric").pid(), SIGKILL), 0);
  ASSERT_TRUE(procs.get("geometric").wait_for(10s));
  std::size_t before = 0;
  {
    std::lock_guard lock(fake.mutex);
    before = fake.steps["r1"].size();
  }
  start({"--level", "geometric"}, "geometric-2");
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 60s));
  const auto last = fake.last_status("r1");
  ASSERT_EQ(last->state(), msg::MISSION_ARRIVED) << last->reason();
  EXPECT_LE(std::hypot(fake.pose("r1").x - 24.6, fake.pose("r1").y - 13.0), 0.5);
  std::lock_guard lock(fake.mutex);
  const auto& steps = fake.steps["r1"];
  ASSERT_GT(steps.size(), before);
  for (std::size_t i = before; i < steps.size(); ++i)
    EXPECT_GE(steps[i].step_index(), 4u) << "after the restart: " << steps[i].reason();
  EXPECT_EQ(fake.plans["r1"].size(), 1u);  // no replan was needed
}

// The simulator silent (no state, no clock) for longer than sim_silence_s:
// the mission is paused with the reason, and resumes when it is back.
TEST_F(PlannerDds, SilentSimulatorPausesTheMissionUntilItReturns) {
  start();
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  fake.tick();
  fake.request("r1", 1, "R4/bookcase");
  ASSERT_TRUE(fake.run([&] { return std::hypot(fake.pose("r1").x - 2.5, fake.pose("r1").y - 13.0) > 1.0; },
                       [] {}, 30s));
  // Silence: nothing written for up to 10 s.
  ASSERT_TRUE(fzm::testing::wait_until(
      [&] {
        const auto s = fake.last_status("r1");
        return s && s->state() == msg::MISSION_PAUSED;
      },
      10s))
      << "the mission was not paused";
  EXPECT_THAT(fake.last_status("r1")->reason(), HasSubstr("simulator"));
  ASSERT_TRUE(fake.run([&] { return fake.ended("r1"); }, [] {}, 60s));
  EXPECT_EQ(fake.last_status("r1")->state(), msg::MISSION_ARRIVED) << fake.last_status("r1")->reason();
  std::lock_guard lock(fake.mutex);
  bool resumed = false;
  for (const auto& s : fake.statuses["r1"])
    resumed =
        resumed || (s.state() == msg::MISSION_EXECUTING && s.reason().find("resumed") != std::string::npos);
  EXPECT_TRUE(resumed);
}

// --exit-on-clock-end: the simulator, once heard, silent for sim_exit_after_s (5 s):
// exit status 3, as fzm-navigator and fzm-arm (the run did not end, its simulator vanished).
TEST_F(PlannerDds, ExitsAfterTheSimulatorsSilenceIfAsked) {
  start({"--exit-on-clock-end"});
  start({}, "stays");
  fake.add_robot("r1", 2.5, 13.0, 0.0);
  ready();
  for (int i = 0; i < 25; ++i) {  // 0.5 s of a live simulator, then silence
    fake.tick();
    std::this_thread::sleep_for(20ms);
  }
  const auto status = procs.get("planner").wait_for(15s);
  ASSERT_TRUE(status) << "fzm-planner --exit-on-clock-end did not exit after the simulator's silence";
  EXPECT_EQ(status->shell_code(), 3) << status->describe();
  EXPECT_TRUE(procs.get("stays").running());
}

}  // namespace
}  // namespace fzm::planner
