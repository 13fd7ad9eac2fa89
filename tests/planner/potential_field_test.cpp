#include "fzm/planner/potential_field.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace fzm::planner {
namespace {

const std::string kOfficeMap = std::string(FZM_SOURCE_DIR) + "/scenarios/office/map.yaml";

LocalMap room(double w, double h, std::vector<Obstacle> obstacles = {}) {
  LocalMap m;
  m.outline = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (std::size_t i = 0; i < 4; ++i) m.walls.push_back({m.outline[i], m.outline[(i + 1) % 4]});
  m.obstacles = std::move(obstacles);
  return m;
}

Obstacle box(double x, double y, double sx, double sy) {
  Obstacle o;
  o.shape = Obstacle::Shape::kBox;
  o.pose = {x, y, 0.0};
  o.size = {sx, sy};
  return o;
}

double min_clearance(const LocalMap& m, const std::vector<Vec2>& path) {
  double c = 1e9;
  for (const Vec2 p : path) c = std::min(c, clearance(m, p).distance_m);
  return c;
}

TEST(PlannerPotentialField, ClearanceOfBoxesCirclesAndWalls) {
  Obstacle circle;
  circle.shape = Obstacle::Shape::kCircle;
  circle.pose = {5, 5, 0};
  circle.radius = 0.5;
  const LocalMap m = room(10, 10, {box(2, 2, 1.0, 2.0), circle});
  EXPECT_NEAR(clearance(m, {3.5, 2}).distance_m, 1.0, 1e-12);  // 1 m east of the box's face
  EXPECT_NEAR(clearance(m, {3.5, 2}).away.x, 1.0, 1e-12);
  EXPECT_NEAR(clearance(m, {2, 2.5}).distance_m, -0.5, 1e-12);  // inside: negative
  EXPECT_NEAR(clearance(m, {5, 6.5}).distance_m, 1.0, 1e-12);
  EXPECT_NEAR(clearance(m, {9.8, 8}).distance_m, 0.2, 1e-12);  // the east wall
  EXPECT_NEAR(clearance(m, {9.8, 8}).away.x, -1.0, 1e-12);
}

TEST(PlannerPotentialField, OpenRoomGoesStraightWithEvenlySpacedSubgoals) {
  const LocalMap m = room(10, 6);
  const SubgoalPlan plan = plan_subgoals(m, {1, 3}, {9, 3});
  ASSERT_TRUE(plan.reached) << plan.reason;
  EXPECT_EQ(plan.escapes, 0);
  ASSERT_GE(plan.subgoals.size(), 7u);
  EXPECT_EQ(plan.subgoals.back(), (Vec2{9, 3}));
  for (std::size_t i = 0; i < plan.subgoals.size(); ++i) {
    EXPECT_NEAR(plan.subgoals[i].y, 3.0, 1e-6);
    if (i > 0) {
      EXPECT_GT(plan.subgoals[i].x, plan.subgoals[i - 1].x);
    }
  }
}

TEST(PlannerPotentialField, GoesAroundAnObstacleOnTheWay) {
  const LocalMap m = room(10, 6, {box(5, 3, 1.0, 1.0)});
  const SubgoalPlan plan = plan_subgoals(m, {1, 3.1}, {9, 3.1});
  ASSERT_TRUE(plan.reached) << plan.reason;
  EXPECT_GT(min_clearance(m, plan.path), 0.2);  // never touches the box or a wall
}

TEST(PlannerPotentialField, EscapesTheLocalMinimumOfACup) {
  // A cup open towards the start, the target behind it: the classic trap.
  const LocalMap m = room(12, 8, {box(6, 4, 0.3, 3.0), box(5.0, 5.35, 2.0, 0.3), box(5.0, 2.65, 2.0, 0.3)});
  const SubgoalPlan plan = plan_subgoals(m, {1, 4}, {10, 4});
  ASSERT_TRUE(plan.reached) << plan.reason;
  EXPECT_GE(plan.escapes, 1);
  EXPECT_GT(min_clearance(m, plan.path), 0.0);
  EXPECT_EQ(plan.subgoals.back(), (Vec2{10, 4}));
}

TEST(PlannerPotentialField, EnclosedTargetIsReportedUnreachable) {
  const LocalMap m =
      room(10, 10, {box(7, 5, 3.0, 0.3), box(7, 7, 3.0, 0.3), box(5.5, 6, 0.3, 2.3), box(8.5, 6, 0.3, 2.3)});
  const SubgoalPlan plan = plan_subgoals(m, {1, 6}, {7, 6});
  EXPECT_FALSE(plan.reached);
  EXPECT_THAT(plan.reason, ::testing::HasSubstr("cannot be reached"));
}

TEST(PlannerPotentialField, OfficeSectorsHaveGapsAtTheirGateways) {
  const TopologicalMap map = load_map(kOfficeMap);
  const std::size_t c2 = *map.find_sector("C2");
  const LocalMap m = local_map(map, c2);
  // D4 (C2 (4, 2), 1.4 m wide) leaves a gap in the north wall: at the door's centre the
  // nearest wall is a jamb 0.7 m away, or the south wall 2 m away.
  EXPECT_NEAR(clearance(m, {4, 2}).distance_m, 0.7, 1e-9);
  // O2 (the diagonal (-2, 3)-(0, 0), 3.61 m) opens the whole west end: at
  // (0, 1) the nearest walls are the south wall's end (0, 0) and the stub
  // (0, 2)-(0, 3) of R2's wall, 1 m away each.
  EXPECT_NEAR(clearance(m, {0, 1}).distance_m, 1.0, 1e-9);
  // D1 (C2 (-2, 3), 1.4 m) cuts its gap from the north edge: 0.7 m to the jamb.
  EXPECT_NEAR(clearance(m, {-2, 3}).distance_m, 0.7, 1e-9);
  // Plan the step "traverse-corridor C2" of experiment 3: from the cross D1
  // target, 0.6 m past D1, round the stub to 1 m before D7.
  const SubgoalPlan plan = plan_subgoals(m, {-2, 2.4}, {11, 1});
  ASSERT_TRUE(plan.reached) << plan.reason;
  EXPECT_GT(min_clearance(m, plan.path), 0.35);
}

TEST(PlannerPotentialField, DeskInR2IsAvoidedOnTheWayToItsPlace) {
  const TopologicalMap map = load_map(kOfficeMap);
  const LocalMap m = local_map(map, *map.find_sector("R2"));
  ASSERT_EQ(m.obstacles.size(), 1u);
  // From just past D4 (R2 (4, 0.6)) round to a pose north of the desk (R2 (4, 6.2)).
  const SubgoalPlan plan = plan_subgoals(m, {4, 0.6}, {4.2, 6.2});
  ASSERT_TRUE(plan.reached) << plan.reason;
  EXPECT_GT(min_clearance(m, plan.path), 0.0);
}

TEST(PlannerPotentialField, RejectsNonPositiveParameters) {
  PotentialFieldParams bad;
  bad.step_m = 0.0;
  EXPECT_THROW(plan_subgoals(room(2, 2), {0.5, 0.5}, {1.5, 1.5}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace fzm::planner
