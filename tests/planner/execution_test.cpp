// The geometric level's execution (Executor) and the topological level's
// mission logic (Mission), without DDS: plans from the shipped office map,
// a point robot that moves towards whatever goal it was given, and the two
// levels joined by hand exactly as the topics join them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "fzm/geometry/polygon.hpp"
#include "fzm/planner/execution.hpp"
#include "fzm/planner/mission.hpp"
#include "fzm/planner/planner.hpp"

namespace fzm::planner {
namespace {

using ::testing::HasSubstr;

const std::string kOfficeMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "<verb> <object>" in the chapter's verbs (chapter_verbs), as `fzm plan` prints them.
std::vector<std::string> names(const std::vector<PlanStep>& steps) {
  std::vector<std::string> out;
  const std::vector<Verb> verbs = chapter_verbs(steps);
  for (std::size_t i = 0; i < steps.size(); ++i)
    out.push_back(std::string(to_string(verbs[i])) + " " + steps[i].object);
  return out;
}

// True when the world point lies inside some sector, placed by the map's
// (true, for the shipped map) frames.
bool in_building(const TopologicalMap& map, Vec2 world) {
  for (const Sector& s : map.sectors()) {
    if (point_in_polygon(apply(inverse(s.frame), world), s.outline)) return true;
  }
  return false;
}

// The step reports that sent the robot off its route (no gateway blocked).
std::vector<StepReport> off_route(const std::vector<StepReport>& reports) {
  std::vector<StepReport> out;
  for (const StepReport& r : reports) {
    if (r.state == StepState::kBlocked && r.blocked_gateway.empty()) out.push_back(r);
  }
  return out;
}

void expect_near(Vec2 a, Vec2 b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
}

// Both levels and a point robot that moves up to `stride` towards its goal per tick.
class Levels {
 public:
  Levels(std::shared_ptr<const TopologicalMap> map, Pose2 start, ExecutionParams params = {})
      : map_(std::move(map)),
        planner_(map_),
        mission_("r1", planner_),
        executor_(map_, params),
        pose_(start) {}

  void request(const std::string& place, std::uint32_t id = 1) {
    MissionRequest r;
    r.robot_id = "r1";
    r.request_id = id;
    r.goal_place = place;
    deliver(mission_.on_request(r, pose_));
  }

  // Runs until the mission ends or `ticks` pass; `each` may inject events.
  void run(int ticks, const std::function<void(Levels&)>& each = {}) {
    for (int t = 0; t < ticks && !over(); ++t) {
      if (each) each(*this);
      const auto& g = executor_.active_goal();
      if (g && g->active && moving) {
        const Vec2 d = g->position - pose_.position();
        const double n = norm(d);
        if (n > 1e-12) {
          const double k = std::min(1.0, stride / n);
          pose_ = {pose_.x + k * d.x, pose_.y + k * d.y, std::atan2(d.y, d.x)};
          path.push_back(pose_.position());
        }
      }
      // fzm/mobile/state reaches both levels (the topological one checks arrivals with it).
      deliver(mission_.on_pose(pose_));
      deliver_exec(executor_.on_pose(pose_));
    }
  }

  bool over() const {
    const auto s = mission_.status().state;
    return s == MissionState::kArrived || s == MissionState::kFailed || s == MissionState::kCancelled;
  }

  void deliver(const MissionOutput& out) {
    if (out.status) statuses.push_back(*out.status);
    if (out.plan) {
      plans.push_back(*out.plan);
      deliver_exec(executor_.on_plan(
          {out.plan->request_id, out.plan->revision, out.plan->plan.steps, out.plan->epoch}));
    }
  }
  void deliver_exec(const ExecutionOutput& out) {
    for (const auto& g : out.goals) goals.push_back(g);
    for (const auto& r : out.reports) {
      reports.push_back(r);
      deliver(mission_.on_step(r));
    }
  }

  std::shared_ptr<const TopologicalMap> map_;
  TopologicalPlanner planner_;
  Mission mission_;
  Executor executor_;
  Pose2 pose_;
  double stride = 0.2;
  bool moving = true;  ///< false: the robot goes nowhere by itself (a test sets pose_)
  std::vector<PlanRelease> plans;
  std::vector<MissionStatusReport> statuses;
  std::vector<LocalGoalCommand> goals;
  std::vector<StepReport> reports;
  std::vector<Vec2> path;
};

class Execution : public ::testing::Test {
 protected:
  Execution() : map_(std::make_shared<const TopologicalMap>(load_map(kOfficeMap))), planner_(map_) {}

  ExecPlan plan(std::string_view from, std::string_view to, std::uint32_t request = 1,
                std::uint32_t rev = 1) {
    auto r = planner_.plan(from, to);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return {request, rev, r.ok() ? r.value().steps : std::vector<PlanStep>{}};
  }

  std::shared_ptr<const TopologicalMap> map_;
  TopologicalPlanner planner_;
};

// The step targets the geometric level sends, in the world frame, at the
// places docs/office.md gives them (C1 is turned by 90 degrees).
TEST_F(Execution, Experiment1GoalsLandInTheWorldFrame) {
  Levels l(map_, {7.0, 1.0, std::numbers::pi / 2});
  l.request("R2/desk");
  l.run(2000);
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_EQ(
      names(l.plans.front().plan.steps),
      (std::vector<std::string>{"follow-corridor C1", "traverse-junction J1", "follow-corridor C2",
                                "get-close-to D4", "cross D4", "traverse-room R2", "get-close-to desk"}));
  // Through two openings (a step ending at one is done on either side of its
  // line): never taken for leaving the route.
  EXPECT_TRUE(off_route(l.reports).empty()) << off_route(l.reports).front().reason;
  EXPECT_EQ(l.mission_.status().replans, 0u);
  // Every goal sent lies inside the building.
  for (const auto& g : l.goals)
    EXPECT_TRUE(in_building(*map_, g.position)) << g.position.x << "," << g.position.y;
  const auto& final_goal = l.goals.back();
  expect_near(final_goal.position, {12.0, 12.9});
  EXPECT_TRUE(final_goal.stop_at_goal);
  EXPECT_DOUBLE_EQ(final_goal.tolerance_m, ExecutionParams{}.final_tolerance_m);
  // C1's frame in the world is its map frame (the start sector); J1's is chained through O1.
  const auto c1 = l.executor_.sector_frame(*map_->find_sector("C1"));
  const auto j1 = l.executor_.sector_frame(*map_->find_sector("J1"));
  const auto r2 = l.executor_.sector_frame(*map_->find_sector("R2"));
  ASSERT_TRUE(c1 && j1 && r2);
  expect_near(c1->position(), {8.0, 0.0});
  EXPECT_NEAR(c1->theta, std::numbers::pi / 2, 1e-12);
  expect_near(j1->position(), {4.0, 6.0});
  EXPECT_NEAR(j1->theta, 0.0, 1e-12);
  expect_near(r2->position(), {8.0, 9.0});
}

TEST_F(Execution, StepTargetsInTheWorldFrame) {
  Executor ex(map_);
  const ExecPlan p = plan("start_r1", "R4/bookcase");
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(p);
  std::map<std::string, Vec2> target_of;  // step name -> the last goal of the step
  Pose2 pose{2.5, 13.0, 0.0};
  for (int i = 0; i < 500 && ex.phase() == Executor::Phase::kExecuting; ++i) {
    const std::size_t step = ex.step_index();
    const auto goal = ex.active_goal()->position;
    const bool last_of_step = ex.subgoals().size() == 1;
    pose = {goal.x, goal.y, 0.0};
    if (last_of_step)
      target_of[std::string(to_string(p.steps[step].action)) + " " + p.steps[step].object] = goal;
    ex.on_pose(pose);
  }
  ASSERT_EQ(ex.phase(), Executor::Phase::kFinished);
  // docs/office.md: D1 at (6, 10), D7 at (20, 8), bookcase place (24.6, 13).
  expect_near(target_of.at("get-close-to D1"), {6.0, 10.5});
  expect_near(target_of.at("cross D1"), {6.0, 9.4});             // in C2's frame: D1 opens onto C2 and J1
  expect_near(target_of.at("follow-corridor C2"), {19.0, 8.0});  // the wire's action (ACTION_FOLLOW_CORRIDOR)
  EXPECT_EQ(target_of.count("traverse-junction J1"), 0u);
  expect_near(target_of.at("get-close-to D7"), {19.5, 8.0});
  expect_near(target_of.at("cross D7"), {20.6, 8.0});
  expect_near(target_of.at("traverse-room R4"), {23.6, 13.0});
  expect_near(target_of.at("get-close-to bookcase"), {24.6, 13.0});
}

// Only the start sector's `frame` is read: with every other frame in the
// map wrong, the chain through the gateways still puts every goal in place.
TEST_F(Execution, FramesAreChainedThroughGatewaysNotReadFromTheMap) {
  std::string text = read_text(kOfficeMap);
  // Every sector's frame but R1's (the start) moved and turned.
  int changed = 0;
  for (const char* id : {"R2", "R3", "R4", "C1", "C2", "J1"}) {
    const std::regex frame(std::string("(- id: ") + id +
                           R"(\b[^\n]*\n\s+kind: \w+\s*\n\s+frame: )\{[^}]*\})");
    const std::string before = text;
    text = std::regex_replace(text, frame, "$1{x: 100, y: -40, theta_deg: 33}");
    changed += before != text;
  }
  ASSERT_EQ(changed, 6);
  auto wrong = std::make_shared<const TopologicalMap>(parse_map(text, "wrong-frames.yaml"));
  Executor truth(map_);
  Executor chained(wrong);
  const ExecPlan p = plan("start_r1", "R4/bookcase");
  TopologicalPlanner wrong_planner(wrong);
  const auto q = wrong_planner.plan("start_r1", "R4/bookcase");
  ASSERT_TRUE(q.ok());
  const ExecPlan pw{1, 1, q.value().steps};
  Pose2 pose{2.5, 13.0, 0.0};
  truth.on_pose(pose);
  chained.on_pose(pose);
  truth.on_plan(p);
  chained.on_plan(pw);
  int goals = 0;
  while (truth.phase() == Executor::Phase::kExecuting && goals < 500) {
    ASSERT_EQ(chained.phase(), Executor::Phase::kExecuting);
    ASSERT_EQ(truth.step_index(), chained.step_index());
    expect_near(truth.active_goal()->position, chained.active_goal()->position, 1e-9);
    const Vec2 g = truth.active_goal()->position;
    pose = {g.x, g.y, 0.0};
    truth.on_pose(pose);
    chained.on_pose(pose);
    ++goals;
  }
  EXPECT_EQ(truth.phase(), Executor::Phase::kFinished);
  EXPECT_EQ(chained.phase(), Executor::Phase::kFinished);
  EXPECT_GT(goals, 15);
}

TEST_F(Execution, Experiments2And3ArriveWithTheChaptersPlans) {
  {
    Levels l(map_, {2.5, 13.0, 0.0});
    l.request("C1/c1_goal");
    l.run(2000);
    ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
    EXPECT_EQ(
        names(l.plans.front().plan.steps),
        (std::vector<std::string>{"traverse-room R1", "get-close-to D1", "cross D1", "reverse-junction J1",
                                  "follow-corridor C1", "get-close-to c1_goal"}));
    expect_near(l.pose_.position(), {7.0, 2.5}, ExecutionParams{}.final_tolerance_m);
    // follow-corridor C1 is already past on entering it: the robot is still
    // in J1 (leaving it through O1) on the last step, and not off the route.
    EXPECT_TRUE(off_route(l.reports).empty()) << off_route(l.reports).front().reason;
  }
  {
    Levels l(map_, {2.5, 13.0, 0.0});
    l.request("R4/bookcase");
    l.run(2000);
    ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
    EXPECT_EQ(l.mission_.status().replans, 0u);
    EXPECT_DOUBLE_EQ(l.mission_.status().progress, 1.0);
    // Progress rises monotonically while executing.
    double last = 0.0;
    for (const auto& s : l.statuses) {
      EXPECT_GE(s.progress, last);
      last = s.progress;
    }
    for (const Vec2& p : l.path) EXPECT_TRUE(in_building(*map_, p)) << p.x << "," << p.y;
    EXPECT_TRUE(off_route(l.reports).empty()) << off_route(l.reports).front().reason;
  }
}

// D7 closes (seen on the world topic) while the robot is on its way: the
// step is blocked where the robot is, the topological level replans from
// there without D7, and the robot arrives through D5, R3 and D6.
TEST_F(Execution, ClosedDoorOnTheRouteIsReplannedAround) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  bool closed = false;
  l.run(3000, [&](Levels& lv) {
    if (!closed && lv.executor_.current_sector() == map_->find_sector("C2")) {
      closed = true;
      lv.deliver_exec(lv.executor_.on_gateway_state("D7", false));
    }
  });
  ASSERT_TRUE(closed);
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_EQ(l.mission_.status().replans, 1u);
  ASSERT_EQ(l.plans.size(), 2u);
  const auto& second = l.plans.back();
  EXPECT_EQ(second.revision, 2u);
  EXPECT_THAT(second.plan.blocked_gateways, ::testing::Contains("D7"));
  EXPECT_EQ(
      names(second.plan.steps),
      (std::vector<std::string>{"traverse-corridor C2", "get-close-to D5", "cross D5", "traverse-room R3",
                                "get-close-to D6", "cross D6", "traverse-room R4", "get-close-to bookcase"}));
  // The blocked report says where the robot was, in C2's frame.
  const auto blocked = std::find_if(l.reports.begin(), l.reports.end(),
                                    [](const StepReport& r) { return r.state == StepState::kBlocked; });
  ASSERT_NE(blocked, l.reports.end());
  EXPECT_EQ(blocked->blocked_gateway, "D7");
  EXPECT_EQ(blocked->sector, "C2");
  EXPECT_THAT(blocked->reason, HasSubstr("D7 is closed"));
  // A cancel went out before the new plan's first goal.
  bool cancelled = false;
  for (const auto& g : l.goals) cancelled = cancelled || !g.active;
  EXPECT_TRUE(cancelled);
  expect_near(l.pose_.position(), {24.6, 13.0}, ExecutionParams{}.final_tolerance_m);
}

// Issue 14 item 6: the d7_closed runs that did not arrive. Sweeping the
// closing time of scenarios/office/d7_closed.yaml (30-50 s, every 0.05 s)
// found two windows; the paths below are the failing runs' own, from
// `fzm run --record` (fzm/mobile/state). In both the geometric level kept
// planning sub-goals in C2's local map from a pose outside C2 ("the target
// cannot be reached inside the sector from here; heading straight for the
// target"), drove into a wall, ran out of retries and failed the mission.
//
// 38.20-38.55 s (scenarios/office/d7_closed_at_d5.yaml): D7 closes as the
// robot passes D5's mouth at 0.5 m/s. The replan's first goal, 1 m in front
// of D5, is 0.7 m behind it; the reactive level's U-turn carries it north
// through D2 (across the corridor from D5) into R2. It must be replanned
// from R2.
TEST_F(Execution, RobotCarriedThroughASideDoorIsReplannedFromThatRoom) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  const auto c2 = map_->find_sector("C2");
  // Steps 772-838 of the failing run (closing at 38.30 s, step 766), every 6th.
  const std::vector<Vec2> u_turn{{16.84, 8.13}, {16.91, 8.26}, {16.93, 8.40}, {16.92, 8.55},
                                 {16.90, 8.70}, {16.85, 8.84}, {16.78, 8.97}, {16.69, 9.08},
                                 {16.61, 9.20}, {16.59, 9.35}, {16.65, 9.49}, {16.76, 9.59}};
  bool closed = false;
  std::size_t carried = 0;
  l.run(3000, [&](Levels& lv) {
    if (!closed && lv.executor_.current_sector() == c2 && lv.pose_.x >= 16.7) {
      closed = true;
      lv.deliver_exec(lv.executor_.on_gateway_state("D7", false));
      lv.moving = false;
    }
    if (closed && carried < u_turn.size()) {
      lv.pose_ = {u_turn[carried].x, u_turn[carried].y, 0.0};
      lv.moving = ++carried == u_turn.size();
    }
  });
  ASSERT_TRUE(closed);
  ASSERT_EQ(l.plans.size(), 3u);
  // The second plan goes back to D5 from C2: the goal behind the robot.
  EXPECT_EQ(names(l.plans[1].plan.steps).front(), "traverse-corridor C2");
  const auto off = off_route(l.reports);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].revision, 2u);
  EXPECT_EQ(off[0].sector, "R2");
  EXPECT_THAT(off[0].reason, HasSubstr("off the route: the robot is in R2 (through D2)"));
  // Its pose is in R2's frame (origin at the world's (8, 9)), a robot radius past D2's line.
  EXPECT_GE(off[0].pose.y, ExecutionParams{}.field.robot_radius_m);
  EXPECT_NEAR(off[0].pose.x, 8.6, 0.1);
  // The third plan starts in R2 and leaves it by a door; D7 stays the only blocked gateway.
  const auto& third = l.plans[2].plan;
  ASSERT_FALSE(third.steps.empty());
  EXPECT_EQ(map_->sectors()[third.steps.front().sector].id, "R2");
  EXPECT_THAT(names(third.steps), ::testing::Contains("cross D2"));
  EXPECT_THAT(names(third.steps), ::testing::Contains("cross D5"));
  EXPECT_EQ(l.mission_.blocked(), (std::vector<std::string>{"D7"}));
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_EQ(l.mission_.status().replans, 2u);
  expect_near(l.pose_.position(), {24.6, 13.0}, ExecutionParams{}.final_tolerance_m);
}

// 47.20-47.25 s: D7 closes on the robot in the doorway (crossing it, 0.06 m
// before the door's line); the leaf pushes it through into R4. The closed
// door is behind it now: replanned from R4, straight to the bookcase.
TEST_F(Execution, RobotPushedThroughAClosingDoorIsReplannedFromBeyondIt) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  // Steps 945-990 of the failing run (closing at 47.20 s, step 944), every 15th.
  const std::vector<Vec2> pushed{{19.97, 8.01}, {20.26, 8.04}, {20.63, 8.04}, {20.99, 7.96}};
  bool closed = false;
  std::size_t carried = 0;
  l.run(3000, [&](Levels& lv) {
    const auto step = lv.executor_.step_index();
    if (!closed && lv.plans.size() == 1 && step < lv.plans[0].plan.steps.size() &&
        names(lv.plans[0].plan.steps)[step] == "cross D7" && lv.pose_.x >= 19.9) {
      closed = true;
      lv.deliver_exec(lv.executor_.on_gateway_state("D7", false));
      lv.moving = false;
    }
    if (closed && carried < pushed.size()) {
      lv.pose_ = {pushed[carried].x, pushed[carried].y, 0.0};
      lv.moving = ++carried == pushed.size();
    }
  });
  ASSERT_TRUE(closed);
  ASSERT_EQ(l.plans.size(), 3u);
  const auto off = off_route(l.reports);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].sector, "R4");
  EXPECT_THAT(off[0].reason, HasSubstr("off the route: the robot is in R4 (through D7)"));
  EXPECT_EQ(names(l.plans[2].plan.steps),
            (std::vector<std::string>{"traverse-room R4", "get-close-to bookcase"}));
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_EQ(l.mission_.status().replans, 2u);
  expect_near(l.pose_.position(), {24.6, 13.0}, ExecutionParams{}.final_tolerance_m);
}

// A step ending at an opening is done within the via tolerance of the
// opening's line, on either side of it; experiment 2 in lockstep leaves J1
// through O1 that way, then skips follow-corridor C1 as already past. The
// robot, still in J1, is not off the route until it has been wholly inside C1.
TEST_F(Execution, LeavingThroughAnOpeningIsNotOffTheRoute) {
  Executor ex(map_);
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(plan("start_r1", "C1/c1_goal"));
  const auto junction = 3u;
  for (int i = 0; i < 500 && ex.step_index() < junction; ++i)
    ex.on_pose({ex.active_goal()->position.x, ex.active_goal()->position.y, 0.0});
  ASSERT_EQ(ex.step_index(), junction);
  for (int i = 0; i < 50 && ex.subgoals().size() > 1; ++i)
    ex.on_pose({ex.active_goal()->position.x, ex.active_goal()->position.y, 0.0});
  ASSERT_EQ(ex.subgoals().size(), 1u);
  expect_near(ex.subgoals().front(), {7.0, 6.0});  // O1's centre
  std::vector<StepReport> reports;
  const auto feed = [&](Vec2 p) {
    const auto out = ex.on_pose({p.x, p.y, -std::numbers::pi / 2});
    reports.insert(reports.end(), out.reports.begin(), out.reports.end());
  };
  // The path of the lockstep run: done 0.45 m short of O1's line, inside J1.
  for (const Vec2 p : {Vec2{6.84, 6.45}, Vec2{6.84, 6.42}, Vec2{6.86, 6.3}, Vec2{6.9, 6.1}, Vec2{6.95, 5.8}})
    feed(p);
  EXPECT_GT(ex.step_index(), junction);
  EXPECT_EQ(ex.phase(), Executor::Phase::kExecuting);
  EXPECT_TRUE(off_route(reports).empty()) << off_route(reports).front().reason;
  // Wholly inside C1, then back into J1 (0.6 m past O1's line): off the route.
  feed({7.0, 5.0});
  EXPECT_TRUE(off_route(reports).empty());
  feed({7.0, 6.6});
  const auto off = off_route(reports);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].sector, "J1");
  EXPECT_THAT(off[0].reason, HasSubstr("the robot is in J1 (through O1)"));
  EXPECT_EQ(ex.phase(), Executor::Phase::kWaitingForPlan);
  ASSERT_TRUE(ex.active_goal());
  EXPECT_FALSE(ex.active_goal()->active);  // stopped until the replan comes
}

// Without a door sensor: the navigator stuck in front of D7 blocks it.
TEST_F(Execution, NavigatorStuckBeforeADoorBlocksIt) {
  Executor ex(map_);
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(plan("start_r1", "R4/bookcase"));
  const auto cross_d7 = 5u;
  for (int i = 0; i < 500 && ex.step_index() < cross_d7; ++i)
    ex.on_pose({ex.active_goal()->position.x, ex.active_goal()->position.y, 0.0});
  ASSERT_EQ(ex.step_index(), cross_d7);
  // The first time: back to get-close-to D7, to line up again.
  const auto again = ex.on_nav_status(ex.active_goal()->goal_id, NavFeedback::kStuck);
  ASSERT_EQ(again.reports.size(), 1u);
  EXPECT_EQ(again.reports[0].state, StepState::kActive);
  EXPECT_THAT(again.reports[0].reason, HasSubstr("approaching it again"));
  EXPECT_EQ(ex.step_index(), cross_d7 - 1);
  ASSERT_EQ(again.goals.size(), 1u);
  expect_near(again.goals[0].position, {19.5, 8.0});
  EXPECT_DOUBLE_EQ(again.goals[0].tolerance_m, ExecutionParams{}.door_tolerance_m);
  // The second time: blocked.
  const auto out = ex.on_nav_status(ex.active_goal()->goal_id, NavFeedback::kStuck);
  ASSERT_EQ(out.reports.size(), 1u);
  EXPECT_EQ(out.reports[0].state, StepState::kBlocked);
  EXPECT_EQ(out.reports[0].blocked_gateway, "D7");
  EXPECT_THAT(out.reports[0].reason, HasSubstr("stuck"));
  EXPECT_EQ(out.reports[0].sector, "C2");
  ASSERT_EQ(out.goals.size(), 1u);
  EXPECT_FALSE(out.goals[0].active);
  EXPECT_EQ(ex.phase(), Executor::Phase::kWaitingForPlan);
}

// Stuck far from any door: skip via points / plan again, then give up.
TEST_F(Execution, StuckAwayFromDoorsRetriesThenFails) {
  ExecutionParams params;
  params.max_retries = 2;
  Executor ex(map_, params);
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(plan("start_r1", "R4/bookcase"));
  const std::size_t traverse_r4 = 6;
  for (int i = 0; i < 500 && ex.step_index() < traverse_r4; ++i)
    ex.on_pose({ex.active_goal()->position.x, ex.active_goal()->position.y, 0.0});
  ASSERT_EQ(ex.step_index(), traverse_r4);
  // Half way into R4, far from D7.
  ex.on_pose({22.5, 10.0, 0.0});
  for (int retry = 1; retry <= 2; ++retry) {
    const auto id = ex.active_goal()->goal_id;
    const auto out = ex.on_nav_status(id, NavFeedback::kStuck);
    ASSERT_EQ(out.goals.size(), 1u);
    EXPECT_TRUE(out.goals[0].active);
    EXPECT_GT(out.goals[0].goal_id, id);
    ASSERT_EQ(out.reports.size(), 1u);
    EXPECT_EQ(out.reports[0].state, StepState::kActive);
    EXPECT_THAT(out.reports[0].reason, HasSubstr("stuck"));
    // A status for the old goal changes nothing.
    EXPECT_TRUE(ex.on_nav_status(id, NavFeedback::kStuck).empty());
  }
  const auto out = ex.on_nav_status(ex.active_goal()->goal_id, NavFeedback::kStuck);
  ASSERT_EQ(out.reports.size(), 1u);
  EXPECT_EQ(out.reports[0].state, StepState::kFailed);
  EXPECT_THAT(out.reports[0].reason, HasSubstr("traverse-room R4"));
  EXPECT_THAT(out.reports[0].reason, HasSubstr("after 2 retries"));
  EXPECT_EQ(ex.phase(), Executor::Phase::kFailed);
}

// A via point before another one counts as passed when the robot has gone by it (beyond the line across
// the path through it, nearer the next one), not only within the via tolerance: the reactive level going
// round an unmapped obstacle that a via point lies next to never comes that close (exp4_as_written).
TEST_F(Execution, ViaPointGoneByCountsAsPassed) {
  Executor ex(map_);
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(plan("start_r1", "R4/bookcase"));
  const std::size_t traverse_r4 = 6;
  for (int i = 0; i < 500 && ex.step_index() < traverse_r4; ++i)
    ex.on_pose({ex.active_goal()->position.x, ex.active_goal()->position.y, 0.0});
  ASSERT_EQ(ex.step_index(), traverse_r4);
  ASSERT_GE(ex.subgoals().size(), 2u) << "R4 is crossed through via points";
  const Vec2 a = ex.subgoals()[0], b = ex.subgoals()[1];
  const double tol = ex.active_goal()->tolerance_m;
  const Vec2 u = (b - a) * (1.0 / norm(b - a));
  const Vec2 n{-u.y, u.x};
  const auto id = ex.active_goal()->goal_id;
  // Beside it, before the line across the path: not passed.
  const Vec2 before = a - 0.3 * u + 0.6 * n;
  ASSERT_GT(distance(before, a), tol);
  EXPECT_TRUE(ex.on_pose({before.x, before.y, 0.0}).goals.empty());
  // Beyond the line but still nearer it than the next one: not passed.
  const Vec2 beside = a + 0.1 * u + 0.6 * n;
  ASSERT_LT(distance(beside, a), distance(beside, b));
  EXPECT_TRUE(ex.on_pose({beside.x, beside.y, 0.0}).goals.empty());
  EXPECT_EQ(ex.active_goal()->goal_id, id);
  // Gone by: beyond the line and nearer the next via point, outside the tolerance of this one.
  const Vec2 by = a + 0.6 * u + 0.4 * n;
  ASSERT_GT(distance(by, a), tol);
  ASSERT_LT(distance(by, b), distance(by, a));
  const auto out = ex.on_pose({by.x, by.y, 0.0});
  ASSERT_EQ(out.goals.size(), 1u);
  expect_near(out.goals[0].position, b);
  EXPECT_TRUE(out.reports.empty()) << "a via point passed is no step done";
  EXPECT_EQ(ex.step_index(), traverse_r4);
}

TEST_F(Execution, NavigatorArrivalAdvancesOnlyForTheActiveGoal) {
  Executor ex(map_);
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(plan("start_r1", "R4/bookcase"));
  const auto first = *ex.active_goal();
  EXPECT_TRUE(ex.on_nav_status(first.goal_id + 7, NavFeedback::kArrived).empty());
  EXPECT_TRUE(ex.on_nav_status(first.goal_id, NavFeedback::kMoving).empty());
  const auto out = ex.on_nav_status(first.goal_id, NavFeedback::kArrived);
  ASSERT_EQ(out.goals.size(), 1u);
  EXPECT_EQ(out.goals[0].goal_id, first.goal_id + 1);
  EXPECT_FALSE(out.goals[0].stop_at_goal);
}

TEST_F(Execution, PlanBeforePoseWaitsAndOldRevisionsAreIgnored) {
  Executor ex(map_);
  const auto out = ex.on_plan(plan("start_r1", "R4/bookcase", 5, 2));
  EXPECT_TRUE(out.empty());
  EXPECT_EQ(ex.phase(), Executor::Phase::kWaitingForPose);
  const auto started = ex.on_pose({2.5, 13.0, 0.0});
  ASSERT_EQ(started.goals.size(), 1u);
  ASSERT_EQ(started.reports.size(), 1u);
  EXPECT_EQ(started.reports[0].state, StepState::kActive);
  EXPECT_EQ(started.reports[0].sector, "R1");
  EXPECT_NEAR(started.reports[0].pose.x, 2.5, 1e-12);  // R1's frame is at the world's origin + (0, 10)
  EXPECT_NEAR(started.reports[0].pose.y, 3.0, 1e-12);
  EXPECT_EQ(ex.phase(), Executor::Phase::kExecuting);
  EXPECT_TRUE(ex.on_plan(plan("start_r1", "R2/desk", 5, 1)).empty());  // an older revision
  EXPECT_TRUE(ex.on_plan(plan("start_r1", "R2/desk", 5, 2)).empty());  // the same one again
  // An empty plan stops the robot.
  const auto stop = ex.on_plan({5, 3, {}});
  ASSERT_EQ(stop.goals.size(), 1u);
  EXPECT_FALSE(stop.goals[0].active);
  EXPECT_EQ(ex.phase(), Executor::Phase::kIdle);
}

TEST_F(Execution, BadParametersAreRefused) {
  ExecutionParams p;
  p.via_tolerance_m = 0.0;
  EXPECT_THROW(Executor(map_, p), std::invalid_argument);
  ExecutionParams q;
  q.field.step_m = -1.0;
  EXPECT_THROW(Executor(map_, q), std::invalid_argument);
}

// ---- the topological level's mission logic ----

TEST_F(Execution, LocaliseUsesTheStartSectorsFrame) {
  const auto c1 = localise(*map_, {7.0, 1.0, std::numbers::pi / 2});
  ASSERT_TRUE(c1.ok());
  EXPECT_EQ(map_->sectors()[c1.value().sector].id, "C1");
  EXPECT_NEAR(c1.value().pose.x, 1.0, 1e-12);
  EXPECT_NEAR(c1.value().pose.y, 1.0, 1e-12);
  EXPECT_NEAR(c1.value().pose.theta, 0.0, 1e-12);
  const auto outside = localise(*map_, {-5.0, -5.0, 0.0});
  ASSERT_FALSE(outside.ok());
  EXPECT_THAT(outside.error().message, HasSubstr("lies in no sector"));
}

TEST_F(Execution, MissionRefusesUnknownPlacesAndStopsTheExecutor) {
  Mission m("r1", planner_);
  const auto out = m.on_request({"r1", 3, "R9/sofa", false, {}, false}, Pose2{2.5, 13.0, 0.0});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kFailed);
  EXPECT_EQ(out.status->request_id, 3u);
  EXPECT_THAT(out.status->reason, HasSubstr("sofa"));
  ASSERT_TRUE(out.plan);
  EXPECT_TRUE(out.plan->plan.steps.empty());
}

TEST_F(Execution, MissionWaitsForAPoseThenPlans) {
  Mission m("r1", planner_);
  const auto waiting = m.on_request({"r1", 1, "R2/desk", false, {}, false}, std::nullopt);
  ASSERT_TRUE(waiting.status);
  EXPECT_EQ(waiting.status->state, MissionState::kPlanning);
  EXPECT_FALSE(waiting.plan);
  const auto planned = m.on_pose({7.0, 1.0, 0.0});
  ASSERT_TRUE(planned.plan);
  EXPECT_EQ(planned.plan->revision, 1u);
  EXPECT_EQ(planned.status->state, MissionState::kExecuting);
  EXPECT_EQ(planned.status->step_count, 7u);
  EXPECT_EQ(planned.status->current_sector, "C1");
  // The same request again (a durable resend) changes nothing.
  EXPECT_FALSE(m.on_request({"r1", 1, "R2/desk", false, {}, false}, Pose2{7.0, 1.0, 0.0}).status);
  // Another robot's request is not this mission's.
  EXPECT_FALSE(m.on_request({"r2", 9, "R4", false, {}, false}, Pose2{7.0, 1.0, 0.0}).status);
}

TEST_F(Execution, MissionCancelStopsTheExecutor) {
  Mission m("r1", planner_);
  m.on_request({"r1", 1, "R4/bookcase", false, {}, false}, Pose2{2.5, 13.0, 0.0});
  const auto out = m.on_request({"r1", 2, "", false, {}, true}, std::nullopt);
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kCancelled);
  ASSERT_TRUE(out.plan);
  EXPECT_TRUE(out.plan->plan.steps.empty());
  EXPECT_EQ(out.plan->revision, 2u);
  // Stale step reports of the old revision are ignored.
  EXPECT_FALSE(m.on_step({1, 1, 0, StepState::kDone, "", "", "R1", {}}).status);
}

TEST_F(Execution, MissionFailsWhenEveryRouteIsBlocked) {
  Mission m("r1", planner_);
  auto out = m.on_request({"r1", 1, "R4/bookcase", false, {}, false}, Pose2{2.5, 13.0, 0.0});
  // Blocked at D1, R1's only door: no route remains.
  out = m.on_step({1, 1, 1, StepState::kBlocked, "D1", "D1 is closed", "R1", {6.0, 0.5, 0.0}});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kFailed);
  EXPECT_THAT(out.status->reason, HasSubstr("no route"));
  EXPECT_THAT(out.status->reason, HasSubstr("D1"));
  ASSERT_TRUE(out.plan);
  EXPECT_TRUE(out.plan->plan.steps.empty());
}

TEST_F(Execution, MissionStepFailureFailsTheMission) {
  Mission m("r1", planner_);
  m.on_request({"r1", 1, "R2/desk", false, {}, false}, Pose2{7.0, 1.0, 0.0});
  const auto out = m.on_step({1, 1, 2, StepState::kFailed, "", "the navigator is stuck", "C2", {}});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kFailed);
  EXPECT_THAT(out.status->reason, HasSubstr("step 2 failed: the navigator is stuck"));
}

// ---- Issue 15: restarts, the arrival check, pauses -------------------------

MissionRequest bookcase_request() {
  return {"r1", 1, "R4/bookcase", false, {}, false};
}

const Pose2 kInC2{17.0, 8.0, 0.0};           // the robot in C2, 9.1 m from the bookcase
const Pose2 kAtBookcase{24.55, 13.05, 0.0};  // within 0.5 m of (24.6, 13)

TEST(MissionEpoch, LockstepEpochIsTheFirstStepPlusOneElseTheWallClock) {
  EXPECT_EQ(instance_epoch(0, 123456789), 1u);      // started with the run: the same in every run
  EXPECT_EQ(instance_epoch(600, 123456789), 601u);  // restarted at step 600
  EXPECT_EQ(instance_epoch(std::nullopt, 123456789), 123456789u);  // real time
  EXPECT_EQ(instance_epoch(std::nullopt, 0), 1u);                  // never 0 (a plan of no instance)
}

// The d6b2bc5 failure: the topological level restarted with the robot in C2
// re-planned request 1 as revision 1, and took the older instance's step
// reports (still held by the geometric level's transient-local writer) for
// its own: "arrived at bookcase" 7.85 m from it.
TEST_F(Execution, RestartedMissionIgnoresTheOlderInstancesStepReports) {
  MissionOptions o;
  o.epoch = 601;
  Mission m("r1", planner_, o);
  const auto out = m.on_request(bookcase_request(), kInC2);
  ASSERT_TRUE(out.plan);
  EXPECT_EQ(out.plan->epoch, 601u);
  EXPECT_EQ(out.plan->revision, 1u);
  ASSERT_EQ(out.plan->plan.steps.size(), 5u);  // from C2: follow C2, D7 (2), R4, bookcase
  EXPECT_EQ(out.status->epoch, 601u);
  // The older instance's reports on its own (request 1, revision 1), epoch 1.
  for (std::uint32_t i = 0; i < 5; ++i) {
    StepReport old{1, 1, i, StepState::kDone, "", "old", "C2", {9.0, 1.0, 0.0}};
    old.epoch = 1;
    EXPECT_FALSE(m.on_step(old).status) << "step " << i;
  }
  EXPECT_EQ(m.status().state, MissionState::kExecuting);
  EXPECT_EQ(m.status().current_step, 0u);
  // Its own epoch's reports count.
  StepReport mine{1, 1, 0, StepState::kDone, "", "follow-corridor C2", "C2", {9.0, 1.0, 0.0}};
  mine.epoch = 601;
  ASSERT_TRUE(m.on_step(mine).status);
  EXPECT_EQ(m.status().current_step, 1u);
}

// Even a report of its own plan does not end a mission `arrived` unless the
// robot's own pose is at the goal: it plans again from where the robot is.
TEST_F(Execution, ArrivalNeedsTheRobotsOwnPoseAtTheGoal) {
  MissionOptions o;
  o.epoch = 7;
  Mission m("r1", planner_, o);
  m.on_request(bookcase_request(), kInC2);
  StepReport last{1, 1, 4, StepState::kDone, "", "get-close-to bookcase", "R4", {4.6, 13.0, 0.0}};
  last.epoch = 7;
  auto out = m.on_step(last);
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kExecuting);
  EXPECT_THAT(out.status->reason, HasSubstr("m from bookcase"));
  EXPECT_EQ(out.status->replans, 1u);
  ASSERT_TRUE(out.plan);
  EXPECT_EQ(out.plan->revision, 2u);
  EXPECT_EQ(names(out.plan->plan.steps).front(), "traverse-corridor C2");  // from the robot's pose
  // At the goal: arrived.
  EXPECT_FALSE(m.on_pose(kAtBookcase).status);
  last.revision = 2;
  out = m.on_step(last);
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kArrived) << out.status->reason;
  EXPECT_EQ(out.status->reason, "arrived at bookcase");
}

TEST_F(Execution, FalseArrivalsEndInFailureAfterTheReplanLimit) {
  MissionOptions o;
  o.max_replans = 2;
  Mission m("r1", planner_, o);
  m.on_request(bookcase_request(), kInC2);
  MissionOutput out;
  for (std::uint32_t rev = 1; rev <= 3; ++rev)
    out = m.on_step({1, rev, 4, StepState::kDone, "", "done", "R4", {4.6, 13.0, 0.0}});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kFailed);
  EXPECT_THAT(out.status->reason, HasSubstr("gave up after 2 replans"));
}

TEST_F(Execution, PausedMissionMovesOnUnderneathAndResumes) {
  Mission m("r1", planner_);
  m.on_request(bookcase_request(), Pose2{2.5, 13.0, 0.0});
  auto out = m.pause("no clock or state from the simulator for 2.0 s");
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kPaused);
  EXPECT_THAT(out.status->reason, HasSubstr("simulator"));
  EXPECT_FALSE(m.pause("again").status);
  // A report written before the silence still moves the mission on; it stays paused.
  out = m.on_step({1, 1, 0, StepState::kDone, "", "traverse-room R1", "R1", {}});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kPaused);
  EXPECT_EQ(out.status->current_step, 1u);
  out = m.resume("resumed: the simulator is back");
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kExecuting);
  EXPECT_THAT(out.status->reason, HasSubstr("resumed"));
  EXPECT_FALSE(m.resume("again").status);
  // A mission that is over is not paused.
  m.on_request({"r1", 2, "", false, {}, true}, std::nullopt);
  EXPECT_FALSE(m.pause("silent").status);
  EXPECT_EQ(m.status().state, MissionState::kCancelled);
}

// Plans are named by (epoch, request, revision): a restarted topological
// level's revision 1 replaces the older instance's revision 3 (d6b2bc5
// dropped it as old news), and the older instance's plans are ignored after.
TEST_F(Execution, NewEpochsPlanReplacesTheOldInstancesWhateverItsRevision) {
  Executor ex(map_);
  ex.on_pose({2.5, 13.0, 0.0});
  ExecPlan old = plan("start_r1", "R4/bookcase", 1, 3);
  old.epoch = 1;
  ex.on_plan(old);
  ASSERT_EQ(ex.phase(), Executor::Phase::kExecuting);
  ExecPlan fresh = plan("start_r1", "R2/desk", 1, 1);
  fresh.epoch = 601;
  const auto out = ex.on_plan(fresh);
  ASSERT_FALSE(out.reports.empty());
  EXPECT_EQ(out.reports.front().epoch, 601u);
  EXPECT_EQ(out.reports.front().revision, 1u);
  old.revision = 4;
  EXPECT_TRUE(ex.on_plan(old).empty());
  EXPECT_EQ(ex.active_goal()->goal_id, out.goals.back().goal_id);
}

// The d6b2bc5 failure the other way round: a geometric level restarted with
// the robot in C2 began the latched plan at step 0 (traverse R1, cross D1,
// ...) and one mission failed "stuck on step 2 (cross D1)". It resumes at
// the step the robot is in, and goal ids start where it is told.
TEST_F(Execution, RestartedGeometricLevelResumesAtTheStepTheRobotIsIn) {
  Executor ex(map_, {}, 5001);
  Pose2 pose{12.0, 8.0, 0.0};  // in C2
  ex.on_pose(pose);
  const auto started = ex.on_plan(plan("start_r1", "R4/bookcase"));
  EXPECT_EQ(ex.resumed_at(), 3u);  // traverse-corridor C2
  ASSERT_FALSE(started.reports.empty());
  EXPECT_EQ(started.reports.front().step_index, 3u);
  ASSERT_FALSE(started.goals.empty());
  EXPECT_EQ(started.goals.front().goal_id, 5001u);
  // A point robot driven by its goals arrives, never back through R1.
  std::vector<StepReport> reports(started.reports);
  for (int t = 0; t < 3000 && ex.phase() == Executor::Phase::kExecuting; ++t) {
    const Vec2 d = ex.active_goal()->position - pose.position();
    const double k = std::min(1.0, 0.2 / std::max(norm(d), 1e-12));
    pose = {pose.x + k * d.x, pose.y + k * d.y, std::atan2(d.y, d.x)};
    EXPECT_GE(pose.x, 8.0);  // never back into J1 or R1
    const auto out = ex.on_pose(pose);
    reports.insert(reports.end(), out.reports.begin(), out.reports.end());
  }
  ASSERT_EQ(ex.phase(), Executor::Phase::kFinished);
  for (const auto& r : reports) {
    EXPECT_GE(r.step_index, 3u);
    EXPECT_NE(r.state, StepState::kFailed) << r.reason;
  }
  EXPECT_LE(distance(pose.position(), Vec2{24.6, 13.0}), 0.4);
}

// A plan started from the robot's own sector (every new request) starts at step 0.
TEST_F(Execution, FreshPlanFromTheRobotsSectorStartsAtStepZero) {
  Executor ex(map_);
  ex.on_pose({2.5, 13.0, 0.0});
  ex.on_plan(plan("start_r1", "R4/bookcase"));
  EXPECT_EQ(ex.resumed_at(), 0u);
  EXPECT_EQ(ex.step_index(), 0u);
}

// Issue 19 item 3: tracked obstacles standing in the next door (on_tracks).
// The robot moves 0.05 m per tick and the tracks' clock 0.1 s per tick
// (0.5 m/s), so the 3 s dwell passes while the robot is on its way.
class Obstacles : public Execution {
 protected:
  static constexpr double kDt = 0.1;
  // Runs the levels with `tracks(time)` delivered every tick before the pose.
  void run(Levels& l, int ticks, const std::function<std::vector<TrackedObstacle>(double)>& tracks) {
    l.stride = 0.05;
    int tick = 0;
    l.run(ticks, [&](Levels& lv) {
      const double t = kDt * tick++;
      lv.deliver_exec(lv.executor_.on_tracks(t, tracks(t)));
    });
  }
  static TrackedObstacle standing(std::uint32_t id, Vec2 at) {
    TrackedObstacle t;
    t.id = id;
    t.position = at;
    t.size_m = 0.4;
    return t;
  }
  static std::vector<StepReport> blocked(const Levels& l) {
    std::vector<StepReport> out;
    for (const StepReport& r : l.reports)
      if (r.state == StepState::kBlocked) out.push_back(r);
    return out;
  }
  // Where D7 and D1 are in the world (docs/office.md).
  static constexpr Vec2 kD7{20.0, 8.0};
  static constexpr Vec2 kD1{6.0, 10.0};
};

TEST_F(Obstacles, StandingInTheNextDoorBlocksItAndTheRouteGoesAround) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  // A walker stands in D7 (the first plan's door into R4), a little off its middle.
  run(l, 20000, [](double) { return std::vector<TrackedObstacle>{standing(4, {20.1, 8.2})}; });
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  const auto b = blocked(l);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].blocked_gateway, "D7");
  EXPECT_TRUE(b[0].obstacle);
  EXPECT_THAT(b[0].reason, HasSubstr("obstacle in D7: track 4 has stood at (20.10, 8.20) for 3.0 s"));
  EXPECT_EQ(l.mission_.status().replans, 1u);
  ASSERT_EQ(l.plans.size(), 2u);
  EXPECT_THAT(l.plans.back().plan.blocked_gateways, ::testing::Contains("D7"));
  EXPECT_THAT(names(l.plans.back().plan.steps), ::testing::Contains("cross D5"));
  EXPECT_THAT(l.mission_.obstacle_blocked(), ::testing::ElementsAre("D7"));
  EXPECT_TRUE(l.mission_.blocked().empty());
  // The robot never went through D7: it is in R4 by D6 (global x = 20, y 0..7).
  for (const Vec2& p : l.path) EXPECT_FALSE(std::abs(p.x - 20.0) < 0.3 && p.y > 7.0) << p.x << ", " << p.y;
}

TEST_F(Obstacles, WithNoOtherRouteTheRobotWaitsBeforeTheDoorThenGoesOn) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  // A walker stands in D1, R1's only door, for 30 s, then walks off south-west.
  const auto walker = [](double t) {
    if (t < 30.0) return std::vector<TrackedObstacle>{standing(7, kD1)};
    TrackedObstacle w = standing(7, {kD1.x - 0.6 * (t - 30.0), kD1.y - 0.6 * (t - 30.0)});
    w.velocity = {-0.6, -0.6};
    w.moving = true;
    return std::vector<TrackedObstacle>{w};
  };
  std::vector<Executor::Phase> phases;
  std::vector<Pose2> held_at;
  l.stride = 0.05;
  int tick = 0;
  l.run(20000, [&](Levels& lv) {
    const double t = kDt * tick++;
    lv.deliver_exec(lv.executor_.on_tracks(t, walker(t)));
    phases.push_back(lv.executor_.phase());
    if (lv.executor_.phase() == Executor::Phase::kHolding) held_at.push_back(lv.pose_);
    // The mission must never fail while it waits.
    ASSERT_NE(lv.mission_.status().state, MissionState::kFailed) << lv.mission_.status().reason;
  });
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  // Blocked once, by the obstacle; the replan found no other way and took D1 again.
  const auto b = blocked(l);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].blocked_gateway, "D1");
  EXPECT_TRUE(b[0].obstacle);
  ASSERT_EQ(l.plans.size(), 2u);
  EXPECT_THAT(names(l.plans.back().plan.steps), ::testing::Contains("cross D1"));
  EXPECT_TRUE(l.plans.back().plan.blocked_gateways.empty());
  EXPECT_THAT(l.statuses, ::testing::Contains(::testing::Field(&MissionStatusReport::reason,
                                                               HasSubstr("no route avoids D1"))));
  EXPECT_TRUE(l.mission_.obstacle_blocked().empty());  // retried
  // It held still before the door, about approach_m (1 m) in front of it,
  // from its get-close-to step until the walker left (30 s: 300 ticks).
  ASSERT_GT(held_at.size(), 100u);
  for (const Pose2& p : held_at) {
    EXPECT_NEAR(p.x, held_at.front().x, 1e-9);
    EXPECT_NEAR(p.y, held_at.front().y, 1e-9);
  }
  // (the sector step ends within the via tolerance, 0.5 m, of its target)
  EXPECT_GT(distance(held_at.front().position(), kD1), 0.9);
  EXPECT_LT(distance(held_at.front().position(), kD1), 1.6);
  EXPECT_GT(held_at.front().y, kD1.y);  // on R1's side
  const auto holding = std::count(phases.begin(), phases.end(), Executor::Phase::kHolding);
  EXPECT_EQ(static_cast<std::size_t>(holding), held_at.size());
  EXPECT_THAT(l.reports, ::testing::Contains(::testing::Field(
                             &StepReport::reason, HasSubstr("waiting before D1: track 7 stands in it"))));
  EXPECT_THAT(l.reports,
              ::testing::Contains(::testing::Field(&StepReport::reason, HasSubstr("D1 is clear: going on"))));
}

TEST_F(Obstacles, ATrackThatIsNoLongerConfirmedEndsTheWait) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  bool seen_holding = false;
  double left_at = -1.0;
  l.stride = 0.05;
  int tick = 0;
  l.run(20000, [&](Levels& lv) {
    const double t = kDt * tick++;
    // Deleted (absent from the sample) 5 s after the robot started waiting.
    if (lv.executor_.phase() == Executor::Phase::kHolding && !seen_holding) {
      seen_holding = true;
      left_at = t + 5.0;
    }
    std::vector<TrackedObstacle> tracks;
    if (left_at < 0.0 || t < left_at) tracks.push_back(standing(2, {kD1.x + 0.2, kD1.y + 0.1}));
    lv.deliver_exec(lv.executor_.on_tracks(t, tracks));
  });
  EXPECT_TRUE(seen_holding);
  EXPECT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_EQ(blocked(l).size(), 1u);
}

TEST_F(Obstacles, AMovingTrackPassingThroughTheDoorDoesNothing) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  // Someone walks slowly to and fro through D7 (north-south, 0.3 m/s): in
  // the doorway often, never standing. A second one is slow but flagged
  // moving; a third, not flagged, walks east-west through the door at 0.4 m/s.
  run(l, 20000, [](double t) {
    const double phase = std::fmod(t, 20.0);
    const double y = phase < 10.0 ? 6.5 + 0.3 * phase : 9.5 - 0.3 * (phase - 10.0);
    TrackedObstacle w = standing(1, {kD7.x, y});
    w.velocity = {0.0, phase < 10.0 ? 0.3 : -0.3};
    w.moving = true;
    TrackedObstacle slow = standing(2, {kD7.x - 0.2, kD7.y});
    slow.velocity = {0.05, 0.0};
    slow.moving = true;
    // Not flagged moving (yet), but faster than obstacle_speed_mps: east-west through the door.
    TrackedObstacle fast = standing(3, {kD7.x - 0.6 + 0.4 * std::fmod(t, 3.0), kD7.y});
    fast.velocity = {0.4, 0.0};
    return std::vector<TrackedObstacle>{w, slow, fast};
  });
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_TRUE(blocked(l).empty());
  EXPECT_EQ(l.plans.size(), 1u);
  EXPECT_TRUE(l.executor_.obstacle_doors().empty());
}

TEST_F(Obstacles, AStandingTrackElsewhereDoesNothing) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  run(l, 20000, [](double) {
    return std::vector<TrackedObstacle>{
        standing(1, {12.0, 8.0}),            // in C2, in the way but in no door
        standing(2, {20.0, 3.0}),            // in D6: a door of another route
        standing(3, {kD7.x, kD7.y + 0.55}),  // against D7's jamb: 1.05 m of the 1.4 m left free
        standing(4, {kD7.x - 1.2, kD7.y}),   // 1.2 m in front of D7: beyond obstacle_depth_m
    };
  });
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_TRUE(blocked(l).empty());
  EXPECT_EQ(l.plans.size(), 1u);
  EXPECT_THAT(names(l.plans.back().plan.steps), ::testing::Contains("cross D7"));
}

// A door's jamb, tracked as a body at rest where the ring sees it edge-on:
// its cluster takes in the wall's face, so it is as large as the tracker
// makes anything (1.2 m), centred on the door's edge (as fzm-navigator
// tracked D1's east jamb in office d1_walker: at (6.68, 10.02), then
// (6.70, 10.04)). It is the frame the map already knows, not an obstacle in
// the opening.
TEST_F(Obstacles, AJambTrackedAsALargeBodyAtTheDoorsEdgeDoesNothing) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  run(l, 20000, [](double) {
    TrackedObstacle east = standing(6, {kD1.x + 0.68, kD1.y + 0.02});
    east.size_m = 1.2;
    TrackedObstacle west = standing(8, {kD1.x - 0.72, kD1.y + 0.05});
    west.size_m = 1.2;
    return std::vector<TrackedObstacle>{east, west};
  });
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_TRUE(blocked(l).empty());
  EXPECT_EQ(l.plans.size(), 1u);
}

// A body centred inside the opening still blocks it when it leaves too
// little room, however close to the edge: 1.2 m wide, centred 0.5 m off
// D1's middle, it leaves 0.6 m (the robot needs 0.8).
TEST_F(Obstacles, ALargeBodyCentredInsideTheOpeningNearItsEdgeStillBlocks) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  std::vector<Executor::Phase> phases;
  l.stride = 0.05;
  int tick = 0;
  l.run(3000, [&](Levels& lv) {
    const double t = kDt * tick++;
    TrackedObstacle cart = standing(5, {kD1.x + 0.5, kD1.y});
    cart.size_m = 1.2;
    lv.deliver_exec(lv.executor_.on_tracks(t, {cart}));
    phases.push_back(lv.executor_.phase());
  });
  const auto b = blocked(l);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].blocked_gateway, "D1");
  EXPECT_THAT(phases, ::testing::Contains(Executor::Phase::kHolding));
}

TEST_F(Obstacles, AShortStopInTheDoorDoesNotBlockIt) {
  Levels l(map_, {2.5, 13.0, 0.0});
  l.request("R4/bookcase");
  // Standing in D7 2.5 s out of every 5 (a walker that stops and goes on, and comes back).
  run(l, 20000, [](double t) {
    if (std::fmod(t, 5.0) < 2.5) return std::vector<TrackedObstacle>{standing(1, kD7)};
    TrackedObstacle w = standing(1, {kD7.x, kD7.y + 1.0});
    w.velocity = {0.0, 0.5};
    w.moving = true;
    return std::vector<TrackedObstacle>{w};
  });
  ASSERT_EQ(l.mission_.status().state, MissionState::kArrived) << l.mission_.status().reason;
  EXPECT_TRUE(blocked(l).empty());
}

TEST_F(Execution, MissionRetriesObstacleDoorsWhenNoOtherRouteRemains) {
  Mission m("r1", planner_);
  auto out = m.on_request({"r1", 1, "R4/bookcase", false, {}, false}, Pose2{2.5, 13.0, 0.0});
  ASSERT_TRUE(out.plan);
  // An obstacle stands in D7: around it, through D5.
  StepReport d7{1, 1, 2, StepState::kBlocked, "D7", "obstacle in D7: track 1", "C2", {4.0, 1.0, 0.0}};
  d7.obstacle = true;
  out = m.on_step(d7);
  ASSERT_TRUE(out.plan);
  EXPECT_THAT(names(out.plan->plan.steps), ::testing::Contains("cross D5"));
  EXPECT_THAT(out.plan->plan.blocked_gateways, ::testing::ElementsAre("D7"));
  // D6, R4's other door, is closed: no route avoids D7 and D6; D7 is tried again, D6 stays out.
  out = m.on_step({1, 2, 1, StepState::kBlocked, "D6", "D6 is closed", "C2", {6.0, 1.0, 0.0}});
  ASSERT_TRUE(out.plan);
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kExecuting);
  EXPECT_THAT(out.status->reason, HasSubstr("no route avoids D7"));
  EXPECT_THAT(names(out.plan->plan.steps), ::testing::Contains("cross D7"));
  EXPECT_THAT(out.plan->plan.blocked_gateways, ::testing::ElementsAre("D6"));
  EXPECT_TRUE(m.obstacle_blocked().empty());
  // Closed doors are not retried: D7 closed too leaves no route at all.
  out = m.on_step({1, 3, 1, StepState::kBlocked, "D7", "D7 is closed", "C2", {8.0, 1.0, 0.0}});
  ASSERT_TRUE(out.status);
  EXPECT_EQ(out.status->state, MissionState::kFailed);
  EXPECT_THAT(out.status->reason, HasSubstr("no route"));
}

}  // namespace
}  // namespace fzm::planner
