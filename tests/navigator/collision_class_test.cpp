// The collision classes of the quality benchmark (collision_class.hpp) on
// hand-made encounters whose answer is plain, and the benchmark's worlds
// (clutter.hpp): walkers' routes, the doorway, the dense hall.
#include <gtest/gtest.h>

#include <cmath>

#include "fzm/geometry/polygon.hpp"
#include "fzm/navigator/clutter.hpp"
#include "fzm/navigator/collision_class.hpp"
#include "fzm/navigator/simloop.hpp"

namespace fzm::navigator {
namespace {

using collision::classify_mover_collision;
using collision::CollisionClass;
using collision::escape_possible;
using collision::MotionHistory;
using collision::RobotLimits;
using collision::warning_step;
using geometry::Vec2;

constexpr double kDt = 0.05;

// Robot and mover moving at constant velocities along x for `steps` steps.
MotionHistory straight(Vec2 robot0, Vec2 robot_v, Vec2 mover0, Vec2 mover_v, int steps) {
  MotionHistory h;
  h.dt_s = kDt;
  h.mover_radius_m = 0.25;
  for (int k = 0; k <= steps; ++k) {
    h.robot_position.push_back(robot0 + robot_v * (k * kDt));
    h.robot_velocity.push_back(robot_v);
    h.mover_position.push_back(mover0 + mover_v * (k * kDt));
  }
  return h;
}

// Robot radius 0.35 + mover 0.25: touching at 0.6 m centre to centre.
TEST(CollisionClass, ASlowWalkerIntoAHaltedRobotIsNotItsFault) {
  // From 6 m at 0.3 m/s: 6 - 0.015 k <= 0.6 from k = 360.
  const MotionHistory h = straight({0, 0}, {0, 0}, {6, 0}, {-0.3, 0}, 400);
  const RobotLimits limits;
  // In range (gap <= 5 m) from k = 27; the look-back of 10 s starts at 160.
  EXPECT_EQ(warning_step(h, 360, limits), 160u);
  EXPECT_TRUE(escape_possible(h, 360, limits));
  EXPECT_EQ(classify_mover_collision(h, 360, limits), CollisionClass::kNotAtFault);
}

TEST(CollisionClass, BackingAwayWhenHitIsNotAtFault) {
  // Backing at 0.1 m/s from a walker closing at 0.4 m/s.
  const MotionHistory h = straight({0, 0}, {-0.1, 0}, {3, 0}, {-0.4, 0}, 200);
  // Gap 2.4 - 0.015 k <= 0 from k = 160.
  EXPECT_EQ(classify_mover_collision(h, 160, RobotLimits{}), CollisionClass::kNotAtFault);
}

TEST(CollisionClass, DrivingIntoAStandingWalkerIsAtFault) {
  // 0.5 m/s toward a walker standing 3 m ahead: 3 - 0.025 k <= 0.6 from k = 96.
  const MotionHistory h = straight({0, 0}, {0.5, 0}, {3, 0}, {0, 0}, 120);
  const RobotLimits limits;
  EXPECT_EQ(warning_step(h, 96, limits), 0u);  // in range from the start
  EXPECT_EQ(classify_mover_collision(h, 96, limits), CollisionClass::kAtFault);
}

TEST(CollisionClass, AFastMoverFromTheEdgeOfRangeCannotBeEscaped) {
  // 8 m/s from 7 m: in range from k = 4 (gap 6.4 - 0.4 k <= 5), touching at
  // k = 16: 0.6 s, in which the robot from rest moves 0.18 m at 1 m/s^2 —
  // not the 0.6 m it needs to leave the mover's way.
  const MotionHistory h = straight({0, 0}, {0, 0}, {7, 0}, {-8, 0}, 30);
  const RobotLimits limits;
  EXPECT_EQ(warning_step(h, 16, limits), 4u);
  EXPECT_FALSE(escape_possible(h, 16, limits));
  EXPECT_EQ(classify_mover_collision(h, 16, limits), CollisionClass::kUnavoidable);
  // The same mover at 1 m/s leaves 5 s: a step aside is enough.
  const MotionHistory slow = straight({0, 0}, {0, 0}, {7, 0}, {-1, 0}, 200);
  EXPECT_TRUE(escape_possible(slow, 128, limits));
}

// ------------------------------------------------------------ the worlds

TEST(BenchmarkWorlds, WalkersWalkPlannedRoutesThatMeetTheRobots) {
  clutter::RoomSpec spec;
  spec.moving = 2;
  spec.mover_behavior = sim::MoverBehavior::kPedestrian;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const clutter::Room room = clutter::make_room(spec, seed);
    const auto& movers = room.scenario.world.moving_obstacles;
    ASSERT_EQ(movers.size(), 2u);
    for (const auto& m : movers) {
      EXPECT_EQ(m.behavior, sim::MoverBehavior::kPedestrian);
      EXPECT_TRUE(m.loop);
      EXPECT_GE(m.speed_mps, 0.5);
      EXPECT_LE(m.speed_mps, 1.0);
      // Every waypoint clear of the static obstacles: planned for the
      // radius + 5 cm on a 0.1 m grid, so at least that less half a cell's
      // diagonal (the route's ends are where they were drawn, in a free cell).
      for (const Vec2& p : m.path) {
        for (const auto& o : room.scenario.world.obstacles) {
          sim::Body b;
          b.shape = o.shape;
          b.pose = o.pose;
          EXPECT_GT(simloop::distance_to(b, p), m.shape.radius_m + 0.05 - 0.0708) << "seed " << seed;
        }
      }
    }
    // Repeatable.
    const clutter::Room again = clutter::make_room(spec, seed);
    EXPECT_EQ(again.scenario.world.moving_obstacles.at(1).path, movers.at(1).path);
  }
}

TEST(BenchmarkWorlds, TheDoorwayHasOneDoorAndAWalkerThatStandsInIt) {
  clutter::RoomSpec spec;
  spec.doorway = true;
  const clutter::Room room = clutter::make_room(spec, 3);
  const auto& w = room.scenario.world;
  ASSERT_EQ(w.walls.size(), 6u);  // four sides and the divider's two pieces
  const double gap = w.walls[5].from.y - w.walls[4].to.y;
  EXPECT_NEAR(gap, 1.2, 1e-12);
  ASSERT_EQ(w.moving_obstacles.size(), 1u);
  const auto& m = w.moving_obstacles[0];
  EXPECT_NEAR(m.path.at(1).x, 5.0, 1e-12);
  EXPECT_NEAR(m.path.at(1).y, w.walls[4].to.y + 0.6, 1e-12);
  EXPECT_GE(m.dwell_s.at(1), 5.0);
  EXPECT_LE(m.dwell_s.at(1), 10.0);
  const auto& robot = w.robots.at(0);
  EXPECT_LT(robot.start.x, 5.0 - 2.0);
  EXPECT_GT(std::get<sim::RobotGoal>(room.scenario.goals.at(0)).position.x, 5.0 + 2.0);
}

TEST(BenchmarkWorlds, TheDenseHallAsSpecified) {
  const clutter::HallSpec spec;
  int unreachable = 0, triangles = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const clutter::Room room = clutter::make_hall(spec, seed);
    const auto& obstacles = room.scenario.world.obstacles;
    EXPECT_EQ(obstacles.size(), 40u);
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const auto& o = obstacles[i];
      const double across = 2.0 * o.shape.bounding_radius();
      if (o.shape.kind == sim::ShapeKind::kCylinder) {
        EXPECT_GE(across, 0.3 - 1e-12);
        EXPECT_LE(across, 0.9 + 1e-12);
      }
      if (o.shape.kind == sim::ShapeKind::kPolygon) {
        ++triangles;
        EXPECT_EQ(o.shape.polygon.size(), 3u);
        EXPECT_TRUE(geometry::is_convex_ccw(o.shape.polygon));
        EXPECT_LE(across, 0.9 + 1e-12);
      }
      for (std::size_t j = 0; j < i; ++j) {
        EXPECT_GE(geometry::norm(o.pose.position() - obstacles[j].pose.position()), 1.1);
      }
    }
    const sim::Vec2 start = room.scenario.world.robots.at(0).start.position();
    const auto goal = std::get<sim::RobotGoal>(room.scenario.goals.at(0)).position;
    EXPECT_EQ(room.reachable, clutter::shortest_path(room.scenario, start, goal, 0.40).has_value());
    unreachable += room.reachable ? 0 : 1;
  }
  EXPECT_GT(triangles, 20);  // about a third of 160
  EXPECT_LT(unreachable, 4);
}

TEST(BenchmarkWorlds, EveryCollisionOfARunHasOneClass) {
  clutter::RoomSpec spec;
  spec.moving = 2;
  spec.mover_behavior = sim::MoverBehavior::kDistracted;
  const NavigatorParams params = load_params(std::string(FZM_SOURCE_DIR) + "/config/navigator.yaml");
  const ControllerSet controllers = load_controllers(params);
  unsigned total = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const simloop::RunResult r =
        simloop::run(clutter::make_room(spec, seed).scenario, params, controllers, {0, false});
    const auto& t = r.robots.at(0);
    EXPECT_EQ(t.collisions_at_fault + t.collisions_not_at_fault + t.collisions_unavoidable, t.collisions)
        << "seed " << seed;
    EXPECT_LE(t.collisions_not_at_fault + t.collisions_unavoidable, t.collisions_moving);
    ASSERT_EQ(r.mover_paths.size(), 2u);
    EXPECT_EQ(r.mover_paths[0].size(), r.steps + 1);
    total += t.collisions;
  }
  RecordProperty("collisions", static_cast<int>(total));
}

// The approach cue (tracking.approach_cue) on rooms of the benchmark's
// distracted row, where walkers blind to the robot come out from behind
// boxes at up to 1 m/s and meet the robot before their tracks are
// classified moving. Four short rooms (14-15 s to the goal) that had an
// at-fault collision each without the cue, on the 100-room run that
// measured it (docs/navigator.md, "Navigation quality"): with it, none has.
// The rooms are few and a navigator's run in a room with movers is
// sensitive to small changes, so this guards the mechanism, not the rate;
// the benchmark measures the rate.
TEST(BenchmarkWorlds, TheApproachCueTakesAtFaultCollisionsOutOfDistractedRooms) {
  clutter::RoomSpec spec;
  spec.moving = 2;
  spec.mover_behavior = sim::MoverBehavior::kDistracted;
  NavigatorParams with = load_params(std::string(FZM_SOURCE_DIR) + "/config/navigator_tracking.yaml");
  with.tracking.approach_cue = true;
  // The cue alone: the guard's assumption that what is ahead closes by
  // itself (guard.ahead_closing_mps, on in the file) takes these rooms'
  // collisions out too, with or without the cue.
  with.guard.ahead_closing_mps = 0.0;
  NavigatorParams without = with;
  without.tracking.approach_cue = false;
  const ControllerSet controllers = load_controllers(with);
  for (const std::uint64_t seed : {10u, 44u, 55u, 92u}) {
    const clutter::Room room = clutter::make_room(spec, seed);
    const simloop::RunResult off = simloop::run(room.scenario, without, controllers, {0, false});
    const simloop::RunResult on = simloop::run(room.scenario, with, controllers, {0, false});
    EXPECT_GE(off.robots.at(0).collisions_at_fault, 1u)
        << "seed " << seed << ": the room must hold the encounter";
    EXPECT_EQ(on.robots.at(0).collisions_at_fault, 0u) << "seed " << seed;
    EXPECT_TRUE(on.goals_met) << "seed " << seed;
  }
}

// Doorway rooms the approach cue used to lose (docs/navigator.md, "With
// the approach cue"): driving at the door, the 16 beams hit the divider's
// face near a jamb with one beam, the next seeing through the door; the
// return slides along the face toward the opening as the ring comes nearer,
// and its track's filter reads 0.8-1.5 m/s of closing that its measured
// centroid never made (seed 13: jamb tracks of 36-40 hits born on the face
// at x 4.95 cued at 0.9-0.4 m from 2.45 s; the guard took the robot from
// 0.6 to 0.3 m/s short of the door, it came to a halt there and the walker
// stepped into the door and into it; without the cue it is through at
// 4.3 s). With tracking.tracker.approach_mean_speed_mps the jambs are not
// cued: every one of these arrives without a collision, as without the cue.
TEST(BenchmarkWorlds, TheApproachCueDoesNotHoldTheRobotShortOfTheDoor) {
  clutter::RoomSpec spec;
  spec.doorway = true;
  NavigatorParams with = load_params(std::string(FZM_SOURCE_DIR) + "/config/navigator_tracking.yaml");
  with.tracking.approach_cue = true;
  with.guard.ahead_closing_mps = 0.0;  // the cue alone, as it was measured
  ASSERT_GT(with.tracking.tracker.approach_mean_speed_mps, 0.0);
  NavigatorParams without = with;
  without.tracking.approach_cue = false;
  NavigatorParams unchecked = with;  // the cue as it was: the filter's closing speed alone
  unchecked.tracking.tracker.approach_mean_speed_mps = 0.0;
  const ControllerSet controllers = load_controllers(with);
  // (Seed 58 was a fourth until the escape's planner broke its ties
  // towards the goal: its robot no longer comes to that jamb.)
  for (const std::uint64_t seed : {13u, 49u, 60u}) {
    const clutter::Room room = clutter::make_room(spec, seed);
    const simloop::RunResult off = simloop::run(room.scenario, without, controllers, {0, false});
    const simloop::RunResult before = simloop::run(room.scenario, unchecked, controllers, {0, false});
    const simloop::RunResult on = simloop::run(room.scenario, with, controllers, {0, false});
    ASSERT_TRUE(off.goals_met) << "seed " << seed
                               << ": the room must be one the robot passes without the cue";
    EXPECT_EQ(off.robots.at(0).collisions, 0u) << "seed " << seed;
    EXPECT_FALSE(before.goals_met && before.robots.at(0).collisions == 0)
        << "seed " << seed << ": the room must hold the jambs' cue";
    EXPECT_TRUE(on.goals_met) << "seed " << seed;
    EXPECT_EQ(on.robots.at(0).collisions, 0u) << "seed " << seed;
  }
}

}  // namespace
}  // namespace fzm::navigator
