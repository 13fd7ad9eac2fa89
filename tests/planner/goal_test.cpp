// `fzm goal`'s follower without DDS: what it prints and how it ends.
#include "fzm/planner/goal_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fzm/testing/harness.hpp"

namespace fzm::planner {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

MissionStatusReport status(MissionState state, std::uint32_t step, std::uint32_t replans = 0,
                           std::uint32_t request = 7, std::string robot = "r1") {
  return {std::move(robot), request, state, step, 3, step / 3.0, replans, "C2", "why"};
}

TEST(MissionFollower, PrintsThePlanAndEachStepOnce) {
  MissionFollower f("r1", 7);
  EXPECT_THAT(f.on_plan("r1", {7, 1, {"follow-corridor C1", "cross D4", "get-close-to desk"}, 15.25, {}}),
              ElementsAre("plan revision 1: 3 steps, 15.2 m", "  1. follow-corridor C1", "  2. cross D4",
                          "  3. get-close-to desk"));
  EXPECT_THAT(f.on_status(status(MissionState::kExecuting, 0)),
              ElementsAre("[executing] step 1/3 follow-corridor C1 in C2, 0 %"));
  EXPECT_THAT(f.on_status(status(MissionState::kExecuting, 0)), IsEmpty());  // nothing new
  EXPECT_THAT(f.on_status(status(MissionState::kExecuting, 1)),
              ElementsAre("[executing] step 2/3 cross D4 in C2, 33 %"));
  EXPECT_FALSE(f.exit_code());
  EXPECT_THAT(f.on_status(status(MissionState::kArrived, 3)), ElementsAre("arrived: why (0 replan(s))"));
  EXPECT_EQ(f.exit_code(), kGoalArrived);
  EXPECT_THAT(f.on_status(status(MissionState::kExecuting, 1)), IsEmpty());  // over
}

TEST(MissionFollower, IgnoresOtherRobotsAndRequests) {
  MissionFollower f("r1", 7);
  EXPECT_THAT(f.on_plan("r2", {7, 1, {"cross D4"}, 1.0, {}}), IsEmpty());
  EXPECT_THAT(f.on_plan("r1", {6, 1, {"cross D4"}, 1.0, {}}), IsEmpty());
  EXPECT_THAT(f.on_status(status(MissionState::kArrived, 3, 0, 6)), IsEmpty());
  EXPECT_THAT(f.on_status(status(MissionState::kArrived, 3, 0, 7, "r2")), IsEmpty());
  EXPECT_FALSE(f.exit_code());
}

TEST(MissionFollower, ShowsReplansAndEndsFailedOrCancelled) {
  MissionFollower f("r1", 7);
  f.on_plan("r1", {7, 1, {"a", "b", "c"}, 3.0, {}});
  const auto replanned = f.on_plan("r1", {7, 2, {"x", "y", "z"}, 4.0, {"D7"}});
  ASSERT_FALSE(replanned.empty());
  EXPECT_EQ(replanned.front(), "plan revision 2: 3 steps, 4.0 m (blocked: D7)");
  EXPECT_THAT(f.on_plan("r1", {7, 2, {"x"}, 4.0, {}}), IsEmpty());  // the same revision again
  EXPECT_THAT(f.on_status(status(MissionState::kExecuting, 0, 1)),
              ElementsAre("[executing] step 1/3 x in C2, 0 %, 1 replan(s)"));
  EXPECT_THAT(f.on_status(status(MissionState::kFailed, 0, 1)), ElementsAre("failed: why"));
  EXPECT_EQ(f.exit_code(), kGoalFailed);
  MissionFollower g("r1", 7);
  g.on_status(status(MissionState::kCancelled, 0));
  EXPECT_EQ(g.exit_code(), kGoalCancelled);
}

TEST(MissionFollower, PlanningShowsTheReason) {
  MissionFollower f("r1", 7);
  auto s = status(MissionState::kPlanning, 0);
  s.reason = "waiting for the robot's pose";
  EXPECT_THAT(f.on_status(s), ElementsAre("[planning] waiting for the robot's pose"));
}

// A restarted topological level (a greater epoch) counts its revisions from
// 1 again: its plan is shown; the older instance's statuses are not.
TEST(MissionFollower, FollowsARestartedPlannersEpoch) {
  MissionFollower f("r1", 7);
  f.on_plan("r1", {7, 3, {"a", "b"}, 3.0, {}, 1});
  const auto again = f.on_plan("r1", {7, 1, {"c2", "bookcase"}, 9.4, {}, 601});
  ASSERT_FALSE(again.empty());
  EXPECT_EQ(again.front(), "plan revision 1: 2 steps, 9.4 m");
  EXPECT_THAT(f.on_plan("r1", {7, 4, {"a"}, 1.0, {}, 1}), IsEmpty());  // the older instance's
  auto old = status(MissionState::kArrived, 2);
  old.epoch = 1;
  EXPECT_THAT(f.on_status(old), IsEmpty());
  EXPECT_FALSE(f.exit_code());
  auto paused = status(MissionState::kPaused, 0);
  paused.epoch = 601;
  paused.reason = "no clock or state from the simulator for 2.0 s";
  EXPECT_THAT(f.on_status(paused), ElementsAre("[paused] no clock or state from the simulator for 2.0 s"));
  EXPECT_FALSE(f.exit_code());
}

TEST(GoalCommand, NoPlannerOnTheDomainTimesOut) {
  std::ostringstream out, err;
  GoalCommandOptions o;
  o.robot = "r1";
  o.place = "R2/desk";
  const fzm::testing::DomainLease domain;  // a domain of our own: no planner there
  o.domain = domain.id();
  o.discovery_timeout_s = 0.3;
  EXPECT_EQ(run_goal_command(o, out, err), kGoalTimeout);
  EXPECT_THAT(err.str(), HasSubstr("no planner"));
}

}  // namespace
}  // namespace fzm::planner
