// fzm-navigator as a process, over DDS, against its contract (docs/navigator.md):
// the test plays the simulator. Runs against a replacement navigator too:
// FZM_NAVIGATOR_BIN="my-navigator --flag" (checks are on signs and states,
// not on this implementation's exact numbers, which the unit tests cover).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fake_sim.hpp"
#include "fzm/testing/harness.hpp"

namespace fzm::navigator {
namespace {

using namespace std::chrono_literals;
using fzm::testing::command_for;
using testing::FakeSim;

struct NavigatorDds : ::testing::Test {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  FakeSim sim{domain.id()};

  void start(std::vector<std::string> args = {}) {
    procs.start("navigator", command_for("fzm-navigator", args));
    ASSERT_TRUE(sim.wait_matched(30s)) << "the navigator did not match the contract's topics";
  }

  // Steps robot `id` (at `pose`, clear ring) until its status reports goal
  // `goal_id`: the goal travels on its own topic, so it may arrive a few
  // steps after the first state. Returns the first step that saw it.
  std::optional<std::uint64_t> step_until_goal_seen(const std::string& id, std::uint32_t goal_id,
                                                    const FakeSim::Pose& pose, std::uint64_t& k) {
    for (int i = 0; i < 200; ++i, ++k) {
      sim.clock(k);
      sim.step(id, k, pose);
      const auto st = sim.status(id, k, 10s);
      if (!st) return std::nullopt;
      if (st->goal_id() == goal_id && st->state() != msg::NAV_IDLE) return k;
    }
    return std::nullopt;
  }
};

// Every step of every robot is answered once, stamped with the step it
// answers, whichever of state and scan arrives first; a robot with a goal on
// its left turns CCW and speeds up; one without a goal is idle.
TEST_F(NavigatorDds, AnswersEveryStepOfEveryRobot) {
  start();
  sim.goal("r1", 1, 0.0, 5.0);  // from the origin heading +x: 90 deg to the left
  std::uint64_t k = 0;
  const auto seen = step_until_goal_seen("r1", 1, {}, k);
  ASSERT_TRUE(seen.has_value());
  for (std::uint64_t j = k + 1; j < k + 20; ++j) {
    sim.clock(j);
    sim.step("r2", j, {3.0, 3.0, 0.0, 0.0}, {}, j % 2 == 0);
    sim.step("r1", j, {}, {}, j % 2 == 1);
    for (const char* id : {"r1", "r2"}) {
      const auto cmd = sim.command(id, j, 10s);
      ASSERT_TRUE(cmd.has_value()) << id << " step " << j;
      EXPECT_EQ(cmd->step(), j);
      EXPECT_TRUE(std::isfinite(cmd->delta_heading_rad()) && std::isfinite(cmd->delta_speed_mps()));
      EXPECT_LE(std::abs(cmd->delta_heading_rad()), std::numbers::pi);
      EXPECT_GT(cmd->valid_for_s(), 0.0);
      EXPECT_LE(cmd->valid_for_s(), 60.0);
      const auto st = sim.status(id, j, 10s);
      ASSERT_TRUE(st.has_value());
      if (std::string(id) == "r1") {
        EXPECT_GT(cmd->delta_heading_rad(), 0.0);
        EXPECT_GT(cmd->delta_speed_mps(), 0.0);
        EXPECT_EQ(st->state(), msg::NAV_MOVING);
        EXPECT_EQ(st->goal_id(), 1u);
        EXPECT_NEAR(st->distance_to_goal_m(), 5.0, 1e-9);
        EXPECT_TRUE(std::isinf(st->nearest_obstacle_m()));
      } else {
        EXPECT_EQ(st->state(), msg::NAV_IDLE);
        EXPECT_LE(cmd->delta_speed_mps(), 0.0);
      }
    }
  }
  // Once each: nothing answered twice.
  for (std::uint64_t j = k + 1; j < k + 20; ++j) {
    EXPECT_EQ(sim.commands_at("r1", j), 1u);
    EXPECT_EQ(sim.commands_at("r2", j), 1u);
  }
}

// An obstacle close ahead-left turns the robot right (CW) even with the goal
// ahead, and slows it down; the status reports the obstacle's distance.
TEST_F(NavigatorDds, AvoidsTheNearestObstacle) {
  start();
  sim.goal("r1", 7, 10.0, 0.0);
  std::uint64_t k = 0;
  const FakeSim::Pose moving{0, 0, 0, 0.4};
  ASSERT_TRUE(step_until_goal_seen("r1", 7, moving, k).has_value());
  std::vector<float> ranges(16, std::numeric_limits<float>::infinity());
  ranges[1] = 0.35f;  // 22.5 deg to the left
  ++k;
  sim.clock(k);
  sim.step("r1", k, moving, ranges);
  const auto cmd = sim.command("r1", k, 10s);
  const auto st = sim.status("r1", k, 10s);
  ASSERT_TRUE(cmd && st);
  EXPECT_LT(cmd->delta_heading_rad(), 0.0);
  EXPECT_LT(cmd->delta_speed_mps(), 0.0);
  EXPECT_NEAR(st->nearest_obstacle_m(), 0.35, 1e-6);
}

// At the goal: arrived, braking; a cancelled goal: idle.
TEST_F(NavigatorDds, ArrivesAndCancels) {
  start();
  sim.goal("r1", 2, 1.0, 0.0);
  std::uint64_t k = 0;
  ASSERT_TRUE(step_until_goal_seen("r1", 2, {0, 0, 0, 0.2}, k).has_value());
  ++k;
  sim.step("r1", k, {0.9, 0.0, 0.0, 0.2});
  auto st = sim.status("r1", k, 10s);
  auto cmd = sim.command("r1", k, 10s);
  ASSERT_TRUE(st && cmd);
  EXPECT_EQ(st->state(), msg::NAV_ARRIVED);
  EXPECT_LT(cmd->delta_speed_mps(), 0.0);
  sim.goal("r1", 2, 1.0, 0.0, false);
  bool idle = false;
  for (int i = 0; i < 200 && !idle; ++i) {
    ++k;
    sim.step("r1", k, {0.9, 0.0, 0.0, 0.0});
    st = sim.status("r1", k, 10s);
    ASSERT_TRUE(st.has_value());
    idle = st->state() == msg::NAV_IDLE;
  }
  EXPECT_TRUE(idle);
}

// Half a step (state without scan) past the input deadline: the step is
// answered with a stop, and the status says stopped.
TEST_F(NavigatorDds, IncompleteStepAnsweredWithStop) {
  start();
  sim.goal("r1", 3, 10.0, 0.0);
  std::uint64_t k = 0;
  ASSERT_TRUE(step_until_goal_seen("r1", 3, {0, 0, 0, 0.3}, k).has_value());
  ++k;
  sim.state("r1", k, {0.1, 0, 0, 0.3});  // the scan never comes
  const auto cmd = sim.command("r1", k, 10s);
  const auto st = sim.status("r1", k, 10s);
  ASSERT_TRUE(cmd && st);
  EXPECT_EQ(st->state(), msg::NAV_STOPPED);
  EXPECT_NEAR(cmd->delta_speed_mps(), -0.3, 1e-9);
  EXPECT_EQ(cmd->delta_heading_rad(), 0.0);
}

// Inputs silent past the deadline after a complete step: one stop command.
TEST_F(NavigatorDds, SilentInputsCommandAStop) {
  start();
  sim.goal("r1", 4, 10.0, 0.0);
  std::uint64_t k = 0;
  ASSERT_TRUE(step_until_goal_seen("r1", 4, {0, 0, 0, 0.3}, k).has_value());
  ASSERT_TRUE(sim.command("r1", k, 10s).has_value());
  // The answer to step k, then a second sample for k: the stop.
  ASSERT_TRUE(fzm::testing::wait_until([&] { return sim.all_statuses("r1", k).size() >= 2; }, 10s));
  const auto cmds = sim.all_commands("r1", k);
  const auto sts = sim.all_statuses("r1", k);
  ASSERT_EQ(cmds.size(), 2u);
  EXPECT_EQ(sts[0].state(), msg::NAV_MOVING);
  EXPECT_EQ(sts[1].state(), msg::NAV_STOPPED);
  EXPECT_NEAR(cmds[1].delta_speed_mps(), -0.3, 1e-9);
  EXPECT_EQ(cmds[1].delta_heading_rad(), 0.0);
}

// A step sent again (the simulator resends while it waits) is answered
// again with the same command.
TEST_F(NavigatorDds, RepeatedStepAnsweredAgain) {
  start();
  sim.goal("r1", 5, 0.0, 5.0);
  std::uint64_t k = 0;
  ASSERT_TRUE(step_until_goal_seen("r1", 5, {}, k).has_value());
  ASSERT_TRUE(sim.command("r1", k, 10s).has_value());
  sim.step("r1", k, {});
  ASSERT_TRUE(fzm::testing::wait_until([&] { return sim.commands_at("r1", k) >= 2; }, 10s));
  const auto cmds = sim.all_commands("r1", k);
  EXPECT_EQ(cmds[0].delta_heading_rad(), cmds[1].delta_heading_rad());
  EXPECT_EQ(cmds[0].delta_speed_mps(), cmds[1].delta_speed_mps());
}

// Only the robots named with --robot are served.
TEST_F(NavigatorDds, ServesOnlyNamedRobots) {
  start({"--robot", "r1"});
  for (std::uint64_t k = 0; k < 5; ++k) {
    // r2's samples go first on the same writers, so the navigator has seen
    // them when r1's command for the same step comes back.
    sim.step("r2", k, {});
    sim.step("r1", k, {});
    ASSERT_TRUE(sim.command("r1", k, 10s).has_value());
  }
  EXPECT_EQ(sim.commands_for("r2"), 0u);
}

// --exit-on-clock-end: the last clock sample ends the process, cleanly.
TEST_F(NavigatorDds, ExitsWhenTheClockEnds) {
  start({"--exit-on-clock-end"});
  sim.step("r1", 0, {});
  ASSERT_TRUE(sim.command("r1", 0, 10s).has_value());
  sim.clock(1, false);
  const auto status = procs.get("navigator").wait_for(15s);
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe();
}

// Against a simulator that speaks the lockstep protocol (FakeSim's
// kLockstep mode, as fzm-sim: stamped goals and states, a manifest in every
// clock, step k's data re-sent until answered). The tests above use the
// legacy mode: a driver without the protocol must keep working.
struct NavigatorDdsLockstep : ::testing::Test {
  fzm::testing::DomainLease domain;
  fzm::testing::ProcessGroup procs{domain.id()};
  FakeSim sim{domain.id(), FakeSim::Protocol::kLockstep};

  void start() {
    procs.start("navigator", command_for("fzm-navigator", {"--lockstep-name", "navigator"}));
    ASSERT_TRUE(sim.wait_matched(30s)) << "the navigator did not match the contract's topics";
  }
};

// Step 0's manifest names the goal, so the navigator waits for it and uses
// it from step 0 (the legacy tests must step until it shows up). Every step
// of every robot is answered with a command and a status stamped by the
// navigator, and acknowledged with an ack that lists each status.
TEST_F(NavigatorDdsLockstep, AnswersEveryStepFromTheSamplesItsManifestNames) {
  start();
  sim.goal("r1", 1, 0.0, 5.0);  // stamped step 0, as fzm-sim stamps the scenario's goals
  for (std::uint64_t k = 0; k < 20; ++k) {
    ASSERT_TRUE(sim.lockstep_step(k, {{"r1", {}, {}}, {"r2", {3.0, 3.0, 0.0, 0.0}, {}}}, 10s))
        << "step " << k;
    const auto st = sim.status("r1", k, 1s);
    const auto other = sim.status("r2", k, 1s);
    ASSERT_TRUE(st && other) << "step " << k;
    EXPECT_EQ(st->goal_id(), 1u) << "step " << k;
    EXPECT_EQ(st->state(), msg::NAV_MOVING) << "step " << k;
    EXPECT_EQ(other->state(), msg::NAV_IDLE) << "step " << k;
    EXPECT_EQ(st->origin().writer(), "navigator");
    EXPECT_EQ(st->origin().step(), k);
    EXPECT_EQ(st->origin().seq(), k + 1) << "one status of r1 per step";
    const auto cmds = sim.all_commands("r1", k);
    ASSERT_FALSE(cmds.empty());
    EXPECT_GT(cmds.front().delta_heading_rad(), 0.0) << "the goal is on the left";
    for (const auto& c : cmds)
      EXPECT_EQ(c.delta_heading_rad(), cmds.front().delta_heading_rad()) << "a repeat differs";
    const auto acks = sim.acks("navigator", k);
    ASSERT_FALSE(acks.empty()) << "step " << k;
    bool listed = false;
    for (const auto& m : acks.front().outputs())
      listed = listed || (m.topic() == "fzm/nav/status" && m.key() == "r1" && m.seq() == st->origin().seq());
    EXPECT_TRUE(listed) << "the ack of step " << k << " does not list r1's status";
  }
}

// A scan that does not arrive (a sample lost to a writer that matched
// before the reader knew it) is harmless: the re-send 0.25 s later brings
// it, and the navigator answers the step as usual, without the wall-clock
// stop a driver without the protocol gets (IncompleteStepAnsweredWithStop).
TEST_F(NavigatorDdsLockstep, ALostSampleIsMadeUpByTheResend) {
  start();
  sim.goal("r1", 2, 10.0, 0.0);
  const FakeSim::Pose moving{0, 0, 0, 0.3};
  ASSERT_TRUE(sim.lockstep_step(0, {{"r1", moving, {}}}, 10s));
  int resends = 0;
  ASSERT_TRUE(sim.lockstep_step(1, {{"r1", moving, {}}}, 10s, /*drop_first_scan=*/true, &resends));
  EXPECT_GE(resends, 1);
  const auto st = sim.status("r1", 1, 1s);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->state(), msg::NAV_MOVING);
  EXPECT_EQ(st->goal_id(), 2u);
  ASSERT_TRUE(sim.lockstep_step(2, {{"r1", moving, {}}}, 10s));
}

}  // namespace
}  // namespace fzm::navigator
