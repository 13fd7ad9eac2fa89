// Unit tests of the simulator core, without DDS: geometry checked against
// hand-computed values, the loader's errors, the robots' command handling,
// world changes, goals and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "fzm/sim/loader.hpp"
#include "fzm/sim/simulation.hpp"
#include "fzm/sim/summary.hpp"

namespace fzm::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Scenario scenario_from(const std::string& yaml) {
  return load_scenario_text(yaml, "test.yaml", ".");
}

// A robot at the origin heading +x with one beam straight ahead from its
// centre, and whatever else the test adds.
std::string one_beam_world(const std::string& extra) {
  return R"(
world:
  resolution_m: 0.05
  robots:
    - id: r1
      start: {x: 0, y: 0, theta_deg: 0}
      radius_m: 0.2
      sensors: {count: 1, fov_deg: 1, max_range_m: 5, min_range_m: 0.0, ring_radius_m: 0, height_m: 0.3}
)" + extra;
}

// A planner's MISSION_ARRIVED meets a mission goal only when the ground truth
// agrees: the robot within the goal's tolerance of the place (issue 15: a
// restarted topological level once made a run pass 7.85 m from its goal).
TEST(MissionGoals, AnArrivalFarFromThePlaceIsRefusedOneNearItIsMet) {
  const std::string yaml = one_beam_world(R"(
  sectors:
    - {id: R2, kind: room, frame: {x: -5, y: -5}, outline: [[0, 0], [10, 0], [10, 10], [0, 10]]}
  places:
    - {id: desk, sector: R2, pose: {x: 3, y: 0, theta_deg: 0}}
goals:
  - {robot: r1, place: R2/desk, tolerance_m: 0.5}
)");
  {
    Simulation far(scenario_from(yaml));  // the robot at the origin, 3 m away
    far.mission_arrived("r1");
    EXPECT_FALSE(far.all_goals_met());
    EXPECT_TRUE(far.goals()[0].arrival_refused);
    EXPECT_NEAR(far.goals()[0].distance, 3.0, 1e-9);
  }
  Simulation near(scenario_from(one_beam_world(R"(
  sectors:
    - {id: R2, kind: room, frame: {x: -5, y: -5}, outline: [[0, 0], [10, 0], [10, 10], [0, 10]]}
  places:
    - {id: desk, sector: R2, pose: {x: 0.3, y: 0, theta_deg: 0}}
goals:
  - {robot: r1, place: R2/desk, tolerance_m: 0.5}
)")));
  EXPECT_FALSE(near.all_goals_met());  // no word from the planner yet
  near.mission_arrived("r1");
  EXPECT_TRUE(near.all_goals_met());
  EXPECT_FALSE(near.goals()[0].arrival_refused);
}

TEST(RangeSensor, BeamTowardsAWallAtAKnownDistance) {
  // Wall centred on x = 2.0, 0.1 thick: its face is at x = 1.95.
  Simulation sim(scenario_from(one_beam_world(R"(
  walls:
    - {id: w, from: [2, -2], to: [2, 2]}
)")));
  RangeScanData scan;
  sim.scan(0, scan);
  ASSERT_EQ(scan.ranges_m.size(), 1u);
  EXPECT_NEAR(scan.ranges_m[0], 1.95, 1e-6);
  EXPECT_DOUBLE_EQ(scan.angle_min_rad, 0.0);
}

TEST(RangeSensor, WallOffTheVoxelGridIsWithinOneVoxel) {
  Simulation sim(scenario_from(one_beam_world(R"(
  walls:
    - {id: w, from: [3.02, -2], to: [3.02, 2]}
)")));
  RangeScanData scan;
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 2.97, 0.05);
}

TEST(RangeSensor, NoReturnIsInfinity) {
  Simulation sim(scenario_from(one_beam_world(R"(
  walls:
    - {id: w, from: [6, -2], to: [6, 2]}
)")));
  RangeScanData scan;
  sim.scan(0, scan);
  EXPECT_EQ(scan.ranges_m[0], kInf);
}

TEST(RangeSensor, MovingObstaclesAreSeenExactly) {
  // A cylinder of radius 0.5 at (3, 0): the beam meets it at 2.5 m.
  Simulation sim(scenario_from(one_beam_world(R"(
  moving_obstacles:
    - {id: m, shape: cylinder, radius_m: 0.5, path: [[3, 0], [3, 5]], speed_mps: 1.0}
)")));
  RangeScanData scan;
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 2.5, 1e-9);
  // After 1 s it has moved 1 m away along y: the beam passes below it? No:
  // at (3, 1) a radius-0.5 circle no longer crosses y = 0.
  for (int i = 0; i < 20; ++i) sim.advance();
  sim.scan(0, scan);
  EXPECT_EQ(scan.ranges_m[0], kInf);
}

TEST(RangeSensor, RingAnglesAreRelativeToTheDirectionOfTravel) {
  // Four beams, heading +90 deg: beam 0 looks at -180 deg relative, i.e.
  // world -90 deg (south); a wall at y = -1.05 (face at -1.0) is 1.0 away.
  Simulation sim(scenario_from(R"(
world:
  robots:
    - id: r1
      start: {x: 0, y: 0, theta_deg: 90}
      radius_m: 0.2
      sensors: {count: 4, max_range_m: 5, min_range_m: 0, ring_radius_m: 0}
  walls:
    - {id: s, from: [-3, -1.05], to: [3, -1.05]}
    - {id: e, from: [2.05, -3], to: [2.05, 3]}
)"));
  RangeScanData scan;
  sim.scan(0, scan);
  ASSERT_EQ(scan.ranges_m.size(), 4u);
  EXPECT_NEAR(scan.angle_min_rad, -std::numbers::pi, 1e-12);
  EXPECT_NEAR(scan.angle_increment_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(scan.ranges_m[0], 1.0, 1e-6);  // behind: south
  EXPECT_NEAR(scan.ranges_m[1], 2.0, 1e-6);  // right of travel: east
  EXPECT_EQ(scan.ranges_m[2], kInf);         // ahead: north
  EXPECT_EQ(scan.ranges_m[3], kInf);         // left: west
}

TEST(RangeSensor, RingRadiusShortensTheRange) {
  Simulation sim(scenario_from(R"(
world:
  robots:
    - id: r1
      start: {x: 0, y: 0}
      radius_m: 0.35
      sensors: {count: 1, fov_deg: 1, max_range_m: 5}
  walls:
    - {id: w, from: [2, -2], to: [2, 2]}
)"));
  RangeScanData scan;
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 1.95 - 0.35, 1e-6);
}

TEST(RangeSensor, ClosedDoorBlocksAndOpenDoorPasses) {
  Simulation sim(scenario_from(one_beam_world(R"(
  walls:
    - {id: w, from: [2, -3], to: [2, 3]}
  gateways:
    - {id: D1, kind: door, centre: [2, 0], width_m: 1.0, wall: vertical, open: true}
)")));
  RangeScanData scan;
  sim.scan(0, scan);
  EXPECT_EQ(scan.ranges_m[0], kInf);
  ASSERT_FALSE(sim.apply(CloseGateway{"D1"}));
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 1.95, 1e-9);
  ASSERT_FALSE(sim.apply(OpenGateway{"D1"}));
  sim.scan(0, scan);
  EXPECT_EQ(scan.ranges_m[0], kInf);
  EXPECT_TRUE(sim.apply(CloseGateway{"nope"}).has_value());
}

TEST(RangeSensor, AddMoveRemoveObstacle) {
  Simulation sim(scenario_from(one_beam_world("")));
  RangeScanData scan;
  Obstacle box{"b", {}, {1.5, 0.0, 0.0}};
  box.shape.size_x_m = 1.0;
  box.shape.size_y_m = 1.0;
  ASSERT_FALSE(sim.apply(AddObstacle{box}));
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 1.0, 1e-9);
  EXPECT_TRUE(sim.apply(AddObstacle{box}).has_value());  // duplicate id
  ASSERT_FALSE(sim.apply(MoveObstacle{"b", {3.0, 0.0, 0.0}}));
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 2.5, 1e-9);
  ASSERT_FALSE(sim.apply(RemoveObstacle{"b"}));
  sim.scan(0, scan);
  EXPECT_EQ(scan.ranges_m[0], kInf);
  EXPECT_TRUE(sim.apply(RemoveObstacle{"b"}).has_value());
}

TEST(RangeSensor, StaticObstacleMovedLeavesTheOctree) {
  Simulation sim(scenario_from(one_beam_world(R"(
  obstacles:
    - {id: b, shape: box, size: [1, 1], pose: {x: 1.5, y: 0}}
)")));
  RangeScanData scan;
  sim.scan(0, scan);
  EXPECT_NEAR(scan.ranges_m[0], 1.0, 1e-6);
  ASSERT_FALSE(sim.apply(MoveObstacle{"b", {0.0, 3.0, 0.0}}));
  sim.scan(0, scan);
  EXPECT_EQ(scan.ranges_m[0], kInf);
}

TEST(RangeSensor, NoiseIsSeededAndDeterministic) {
  const std::string yaml = one_beam_world(R"(
  walls:
    - {id: w, from: [2, -2], to: [2, 2]}
)");
  auto noisy = [&](std::uint64_t seed) {
    auto sc = scenario_from(yaml);
    sc.world.robots[0].sensors.noise_std_m = 0.05;
    sc.world.robots[0].sensors.noise_seed = seed;
    Simulation sim(std::move(sc));
    RangeScanData a, b;
    sim.scan(0, a);
    sim.scan(0, b);  // the same step twice: the same noise
    EXPECT_EQ(a.ranges_m, b.ranges_m);
    return a.ranges_m[0];
  };
  EXPECT_EQ(noisy(7), noisy(7));
  EXPECT_NE(noisy(7), noisy(8));
  EXPECT_NEAR(noisy(7), 1.95, 0.3);
}

// ------------------------------------------------------------ arm proximity

// One link of length 1 along +x from the origin, radius 0.05, horizon 0.5.
std::string one_link_arm(const std::string& obstacles) {
  return R"(
world:
  arms:
    - id: a
      base: {x: 0, y: 0}
      links_m: [1.0]
      link_radius_m: 0.05
      link_z_m: 0.2
      scan_horizon_m: 0.5
  obstacles:
)" + obstacles;
}

TEST(LinkProximity, BoxOnTheLeftGivesANegativeDistance) {
  // Box 0.2 x 0.2 centred at (0.5, 0.3): its lower face is at y = 0.2, the
  // link's surface at y = 0.05, so the clearance is 0.15, on the left.
  Simulation sim(
      scenario_from(one_link_arm("    - {id: b, shape: box, size: [0.2, 0.2], pose: {x: 0.5, y: 0.3}}\n")));
  const auto& scan = sim.proximity(0);
  ASSERT_EQ(scan.size(), 1u);
  EXPECT_TRUE(scan[0].left_detected);
  EXPECT_NEAR(scan[0].left_m, -0.15, 1e-6);
  EXPECT_EQ(scan[0].left_body, "obstacle/b");
  EXPECT_FALSE(scan[0].right_detected);
  EXPECT_DOUBLE_EQ(scan[0].right_m, 0.5);
  EXPECT_TRUE(scan[0].contacts.empty());
}

TEST(LinkProximity, NearestOnEachSide) {
  // Right: box face at y = -0.3 -> clearance 0.25. Left: two boxes, the
  // nearer (face at 0.35 -> 0.30) wins over the farther (0.45 -> 0.40).
  Simulation sim(
      scenario_from(one_link_arm(R"(    - {id: r, shape: box, size: [0.2, 0.2], pose: {x: 0.5, y: -0.4}}
    - {id: l1, shape: box, size: [0.2, 0.2], pose: {x: 0.2, y: 0.55}}
    - {id: l2, shape: cylinder, radius_m: 0.1, pose: {x: 0.8, y: 0.45}}
)")));
  const auto& scan = sim.proximity(0);
  EXPECT_TRUE(scan[0].right_detected);
  EXPECT_NEAR(scan[0].right_m, 0.25, 1e-6);
  EXPECT_TRUE(scan[0].left_detected);
  EXPECT_NEAR(scan[0].left_m, -0.30, 1e-6);
  EXPECT_EQ(scan[0].left_body, "obstacle/l2");
}

TEST(LinkProximity, BeyondTheHorizonOrTheLinkEndIsFar) {
  // Beyond the horizon on the left (face at 0.6 -> 0.55 > 0.5), and a box
  // past the link's end (x from 1.2): outside the scan area.
  Simulation sim(
      scenario_from(one_link_arm(R"(    - {id: far, shape: box, size: [0.2, 0.2], pose: {x: 0.5, y: 0.7}}
    - {id: past, shape: box, size: [0.2, 0.2], pose: {x: 1.3, y: 0.2}}
)")));
  const auto& scan = sim.proximity(0);
  EXPECT_FALSE(scan[0].left_detected);
  EXPECT_DOUBLE_EQ(scan[0].left_m, -0.5);
  EXPECT_FALSE(scan[0].right_detected);
}

TEST(LinkProximity, ObstacleReachingIntoTheAreaPastTheEndCounts) {
  // A long box from x = 0.9 to 1.5 at y in [0.3, 0.4]: its nearest point
  // to the link's end cap lies past the end, but part of it is beside the
  // link, on the left.
  Simulation sim(
      scenario_from(one_link_arm("    - {id: b, shape: box, size: [0.6, 0.1], pose: {x: 1.2, y: 0.35}}\n")));
  const auto& scan = sim.proximity(0);
  EXPECT_TRUE(scan[0].left_detected);
  EXPECT_NEAR(scan[0].left_m, -0.25, 1e-6);
}

TEST(LinkProximity, RotatedLinkSides) {
  // The link pointing +y (joint at 90 deg): a box at x = -0.3 is on its left.
  auto sc =
      scenario_from(one_link_arm("    - {id: b, shape: box, size: [0.2, 0.2], pose: {x: -0.3, y: 0.5}}\n"));
  sc.world.arms[0].start_rad = {std::numbers::pi / 2};
  Simulation sim(std::move(sc));
  const auto& scan = sim.proximity(0);
  EXPECT_TRUE(scan[0].left_detected);
  EXPECT_NEAR(scan[0].left_m, -0.15, 1e-6);
}

TEST(LinkProximity, TouchingIsACollision) {
  // Box face at y = 0.05 exactly on the link's surface.
  Simulation sim(
      scenario_from(one_link_arm("    - {id: b, shape: box, size: [0.2, 0.2], pose: {x: 0.5, y: 0.15}}\n")));
  const auto& scan = sim.proximity(0);
  ASSERT_EQ(scan[0].contacts.size(), 1u);
  EXPECT_EQ(scan[0].contacts[0].body, "obstacle/b");
  EXPECT_EQ(sim.collision_count(), 1u);
  EXPECT_EQ(sim.arms()[0].collisions(), 1u);
}

TEST(LinkProximity, LowObstaclesPassBelowTheLinks) {
  Simulation sim(scenario_from(
      one_link_arm("    - {id: b, shape: box, size: [0.2, 0.2], height_m: 0.1, pose: {x: 0.5, y: 0.0}}\n")));
  EXPECT_TRUE(sim.proximity(0)[0].contacts.empty());
  EXPECT_FALSE(sim.proximity(0)[0].left_detected);
}

// ------------------------------------------------------------ collisions

std::string robot_near_box(double gap) {
  // Robot radius 0.35 at the origin; box face at x = 0.35 + gap.
  const double centre = 0.35 + gap + 0.5;
  return R"(
world:
  robots:
    - {id: r1, start: {x: 0, y: 0}, radius_m: 0.35}
  obstacles:
    - {id: b, shape: box, size: [1, 1], pose: {x: )" +
         std::to_string(centre) + R"(, y: 0}}
)";
}

TEST(Collision, ExactlyWhenShapesTouch) {
  {
    Simulation sim(scenario_from(robot_near_box(0.0)));
    ASSERT_EQ(sim.initial_events().size(), 1u);
    EXPECT_EQ(sim.initial_events()[0].body_a, "robot/r1");
    EXPECT_EQ(sim.initial_events()[0].body_b, "obstacle/b");
    EXPECT_NEAR(sim.initial_events()[0].position.x, 0.35, 1e-3);
  }
  {
    Simulation sim(scenario_from(robot_near_box(0.001)));
    EXPECT_TRUE(sim.initial_events().empty());
  }
  {
    Simulation sim(scenario_from(robot_near_box(-0.01)));
    ASSERT_EQ(sim.initial_events().size(), 1u);
    EXPECT_NEAR(sim.initial_events()[0].penetration_m, 0.01, 1e-3);
  }
}

TEST(Collision, OneEventPerNewContact) {
  // Drive into the box at 0.2 m/s; the contact begins once, stays, and the
  // running counts say so.
  Simulation sim(scenario_from(robot_near_box(0.05)));
  int events = 0;
  std::uint64_t first = 0;
  for (int k = 0; k < 40; ++k) {
    sim.command_robot(0, {sim.step(), 0.0, k == 0 ? 0.04 : 0.0, 10.0});
    for (const auto& e : sim.advance()) {
      ++events;
      first = e.step;
      EXPECT_EQ(e.total_count, 1u);
    }
  }
  EXPECT_EQ(events, 1);
  // Speed 0.04 m/s: the 5 cm gap closes after 1.25 s = 25 steps.
  EXPECT_EQ(first, 25u);
  EXPECT_EQ(sim.robots()[0].collisions(), 1u);
}

TEST(Collision, RobotsAgainstEachOther) {
  Simulation sim(scenario_from(R"(
world:
  robots:
    - {id: r1, start: {x: 0, y: 0}, radius_m: 0.3}
    - {id: r2, start: {x: 0.6, y: 0}, radius_m: 0.3}
)"));
  ASSERT_EQ(sim.initial_events().size(), 1u);
  EXPECT_EQ(sim.robots()[0].collisions(), 1u);
  EXPECT_EQ(sim.robots()[1].collisions(), 1u);
}

// ------------------------------------------------------------ mobile robot

RobotSpec test_robot() {
  RobotSpec r;
  r.id = "r";
  r.max_speed_mps = 1.0;
  r.max_accel_mps2 = 1.0;
  r.max_turn_rate_radps = 1.0;
  r.command_timeout_s = 10.0;  // the validity tests below; the safe stop has its own
  return r;
}

TEST(MobileRobot, AppliesChangesWithinLimits) {
  MobileRobot r(test_robot());
  // dt 0.1: at most 0.1 rad and 0.1 m/s per step.
  ASSERT_TRUE(r.command({0, 0.5, 0.05, 1.0}, 0.0));
  r.integrate(0.0, 0.1);
  EXPECT_NEAR(r.pose().theta, 0.1, 1e-12);
  EXPECT_NEAR(r.speed(), 0.05, 1e-12);
  EXPECT_NEAR(r.pose().x, 0.05 * std::cos(0.1) * 0.1, 1e-12);
  EXPECT_NEAR(r.pose().y, 0.05 * std::sin(0.1) * 0.1, 1e-12);
  ASSERT_TRUE(r.command({1, -0.02, 0.9, 1.0}, 0.1));
  r.integrate(0.1, 0.1);
  EXPECT_NEAR(r.pose().theta, 0.08, 1e-12);
  EXPECT_NEAR(r.speed(), 0.15, 1e-12);
}

TEST(MobileRobot, SpeedStaysWithinItsRange) {
  MobileRobot r(test_robot());
  for (int k = 0; k < 30; ++k) {
    ASSERT_TRUE(r.command({0, 0.0, 0.5, 1.0}, k * 0.1));
    r.integrate(k * 0.1, 0.1);
  }
  EXPECT_DOUBLE_EQ(r.speed(), 1.0);
  for (int k = 30; k < 60; ++k) {
    ASSERT_TRUE(r.command({0, 0.0, -0.5, 1.0}, k * 0.1));
    r.integrate(k * 0.1, 0.1);
  }
  EXPECT_DOUBLE_EQ(r.speed(), 0.0);  // min_speed_mps 0: no reversing
}

TEST(MobileRobot, RefusesBadCommandsAndCountsThem) {
  MobileRobot r(test_robot());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(r.command({0, nan, 0.0, 1.0}, 0.0));
  EXPECT_FALSE(r.command({0, 0.0, kInf, 1.0}, 0.0));
  EXPECT_FALSE(r.command({0, 4.0, 0.0, 1.0}, 0.0));  // |dtheta| > pi
  EXPECT_FALSE(r.command({0, 0.0, 1.5, 1.0}, 0.0));  // > whole speed range
  EXPECT_FALSE(r.command({0, 0.0, 0.1, 0.0}, 0.0));  // no validity
  EXPECT_FALSE(r.command({0, 0.0, 0.1, nan}, 0.0));
  EXPECT_EQ(r.refused(), 6u);
  r.integrate(0.0, 0.1);
  EXPECT_EQ(r.pose(), Pose2{});  // nothing integrated
  EXPECT_EQ(r.speed(), 0.0);
}

TEST(MobileRobot, HoldsUntilTheCommandExpiresThenStops) {
  MobileRobot r(test_robot());
  ASSERT_TRUE(r.command({0, 0.0, 0.1, 0.35}, 0.0));  // valid until t = 0.35
  r.integrate(0.0, 0.1);
  EXPECT_NEAR(r.speed(), 0.1, 1e-12);
  r.integrate(0.1, 0.1);  // no new command: holds
  r.integrate(0.2, 0.1);
  r.integrate(0.3, 0.1);
  EXPECT_NEAR(r.speed(), 0.1, 1e-12);
  EXPECT_FALSE(r.command({0, 0.0, kInf, 10.0}, 0.35));  // refused: does not extend the hold
  r.integrate(0.4, 0.1);  // expired: brakes at max deceleration (0.1 m/s per step)
  EXPECT_NEAR(r.speed(), 0.0, 1e-12);
}

ArmSpec test_arm(double time_constant);

// The chapter's robots at 0.5 m/s when their controller dies (issue 15):
// the driver's own command timeout (0.1 s) caps the command's validity
// (0.5 s), then it brakes at the emergency deceleration (2.5 m/s^2).
struct StopRun {
  double distance_m = 0.0;     // driven after the last command
  double time_to_rest_s = -1;  // from the last command to speed 0
  std::vector<SafetyTransition> events;
};
StopRun stop_after_last_command(MobileRobot& r, double dt, double t0) {
  StopRun run;
  const double x0 = r.pose().x;
  for (int k = 1; k <= 100 && run.time_to_rest_s < 0; ++k) {
    r.integrate(t0 + k * dt, dt);
    for (auto& e : r.watch().take()) run.events.push_back(e);
    if (r.speed() == 0.0) run.time_to_rest_s = (k + 1) * dt;
  }
  run.distance_m = r.pose().x - x0;
  return run;
}

RobotSpec chapter_robot() {
  RobotSpec r = test_robot();
  r.max_speed_mps = 0.5;
  r.max_accel_mps2 = 0.5;
  r.command_timeout_s = 0.1;
  r.emergency_decel_mps2 = 2.5;
  return r;
}

MobileRobot robot_at_half_speed(const RobotSpec& spec, double dt, double* t) {
  MobileRobot r(spec);
  for (int k = 0; k < 40; ++k, *t += dt) {
    r.command({0, 0.0, 0.5, 0.5}, *t);
    r.integrate(*t, dt);
  }
  return r;
}

TEST(SafeStop, CommandTimeoutCapsTheValidityAndBrakesAtTheEmergencyDeceleration) {
  const double dt = 0.05;
  double t = 0.0;
  MobileRobot r = robot_at_half_speed(chapter_robot(), dt, &t);
  ASSERT_DOUBLE_EQ(r.speed(), 0.5);
  // The last command: valid for 0.5 s, but the driver times it out after 0.1 s.
  ASSERT_TRUE(r.command({0, 0.0, 0.0, 0.5}, t));
  r.integrate(t, dt);
  const StopRun run = stop_after_last_command(r, dt, t);
  // Blind: 0.1 s at 0.5 m/s (0.05 m, the last command's own step included),
  // then braking at 2.5 m/s^2 in 0.05 s steps (0.0375 m); at rest 0.3 s
  // after the last command.
  EXPECT_LE(run.distance_m, 0.15);
  EXPECT_NEAR(run.distance_m, 0.025 + 0.0375, 1e-9);
  EXPECT_NEAR(run.time_to_rest_s, 0.3, 1e-9);
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_EQ(run.events[0].kind, SafetyKind::kCommandTimeout);
  EXPECT_DOUBLE_EQ(run.events[0].speed, 0.5);
  EXPECT_NEAR(run.events[0].since_command_s, 0.1, 1e-9);
  EXPECT_EQ(run.events[1].kind, SafetyKind::kAtRest);
  EXPECT_NEAR(run.events[1].distance_m, run.distance_m + 0.025, 1e-9);  // with the last command's own step
  // A command resumes (and says so).
  ASSERT_TRUE(r.command({0, 0.0, 0.1, 0.5}, t + 1.0));
  r.integrate(t + 1.0, dt);
  const auto resumed = r.watch().take();
  ASSERT_EQ(resumed.size(), 1u);
  EXPECT_EQ(resumed[0].kind, SafetyKind::kResumed);
  EXPECT_NEAR(r.speed(), 0.025, 1e-12);
}

TEST(SafeStop, OldBehaviourWithoutTheTimeoutDrivesHalfAMetreBlind) {
  // What issue 15 measured on d6b2bc5: valid_for_s 0.5 s held, then the
  // nominal 0.5 m/s^2: 0.50 m and 1.5 s. The barrier's controllers keep it.
  const double dt = 0.05;
  double t = 0.0;
  MobileRobot r = robot_at_half_speed(chapter_robot(), dt, &t);
  r.watch().set_timeout_enabled(false);
  ASSERT_TRUE(r.command({0, 0.0, 0.0, 0.5}, t));
  r.integrate(t, dt);
  const StopRun run = stop_after_last_command(r, dt, t);
  EXPECT_GT(run.distance_m, 0.45);
  EXPECT_TRUE(run.events.empty());
}

TEST(SafeStop, TheLockstepBarrierTimesACommandOut) {
  const double dt = 0.05;
  double t = 0.0;
  MobileRobot r = robot_at_half_speed(chapter_robot(), dt, &t);
  r.watch().set_timeout_enabled(false);  // awaited by the barrier: no sim-time timeout
  r.integrate(t, dt);                    // one step without a command: holds
  EXPECT_DOUBLE_EQ(r.speed(), 0.5);
  r.watch().expire("lockstep step timeout");
  r.integrate(t + dt, dt);
  EXPECT_DOUBLE_EQ(r.speed(), 0.5 - 2.5 * dt);
  const auto events = r.watch().take();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].reason, "lockstep step timeout");
}

TEST(SafeStop, ArmJointsReachExactlyZero) {
  // The chapter's Adept arm at full speed on every joint (60, 90, 120 deg/s).
  ArmSpec spec = test_arm(0.05);
  spec.max_joint_speed_radps = {60 * std::numbers::pi / 180, 90 * std::numbers::pi / 180,
                                120 * std::numbers::pi / 180};
  spec.joint_max_rad = {2.0, 2.0, 2.0};
  spec.command_timeout_s = 0.1;
  Arm arm(spec);
  const double dt = 0.05;
  double t = 0.0;
  for (int k = 0; k < 20; ++k, t += dt) {
    ASSERT_TRUE(arm.command({0, {1.0, -1.0, 1.0}, 0.5}, t));
    arm.integrate(t, dt);
  }
  double rest = -1;
  for (int k = 0; k < 40 && rest < 0; ++k, t += dt) {
    arm.integrate(t, dt);
    if (arm.velocity() == std::vector<double>{0.0, 0.0, 0.0}) rest = (k + 1) * dt;
  }
  // 0.1 s of hold, then the lag and the 1440 deg/s^2 brake: two steps.
  EXPECT_GT(rest, 0.0);
  EXPECT_LE(rest, 0.3);
  const auto events = arm.watch().take();
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[1].kind, SafetyKind::kAtRest);
  for (int k = 0; k < 10; ++k, t += dt) arm.integrate(t, dt);
  EXPECT_EQ(arm.velocity(), (std::vector<double>{0.0, 0.0, 0.0}));  // exactly, and it stays
}

// ------------------------------------------------------------ arm

ArmSpec test_arm(double time_constant) {
  ArmSpec a;
  a.id = "a";
  a.links_m = {0.425, 0.375, 0.1};
  a.joint_min_rad = {-2.0, -2.0, -2.0};
  a.joint_max_rad = {2.0, 2.0, 0.05};
  a.max_joint_speed_radps = {1.0, 1.0, 1.0};
  a.start_rad = {0.0, 0.0, 0.0};
  a.motor_time_constant_s = time_constant;
  a.command_timeout_s = 10.0;  // the validity tests below; the safe stop has its own
  return a;
}

TEST(Arm, MotorModelIsAFirstOrderLag) {
  Arm arm(test_arm(0.1));
  ASSERT_TRUE(arm.command({0, {1.0, -0.5, 0.0}, 10.0}, 0.0));
  arm.integrate(0.0, 0.05);
  const double blend = 1.0 - std::exp(-0.5);
  EXPECT_NEAR(arm.velocity()[0], blend, 1e-12);
  EXPECT_NEAR(arm.velocity()[1], -0.5 * blend, 1e-12);
  EXPECT_NEAR(arm.position()[0], blend * 0.05, 1e-12);
  for (int k = 1; k < 30; ++k) arm.integrate(k * 0.05, 0.05);
  EXPECT_NEAR(arm.velocity()[0], 1.0, 1e-6);
}

TEST(Arm, StopsAtJointLimitsAndWhenTheCommandExpires) {
  Arm arm(test_arm(0.0));
  ASSERT_TRUE(arm.command({0, {0.0, 0.0, 1.0}, 0.2}, 0.0));
  arm.integrate(0.0, 0.1);
  EXPECT_NEAR(arm.position()[2], 0.05, 1e-12);  // limit 0.05 reached within the step
  EXPECT_EQ(arm.velocity()[2], 0.0);
  ASSERT_TRUE(arm.command({0, {1.0, 0.0, 0.0}, 0.15}, 0.1));
  arm.integrate(0.1, 0.1);
  EXPECT_NEAR(arm.position()[0], 0.1, 1e-12);
  arm.integrate(0.2, 0.1);  // still valid at 0.2 (until 0.25)
  arm.integrate(0.3, 0.1);  // expired: tau 0, T = 0 stops at once
  EXPECT_NEAR(arm.position()[0], 0.2, 1e-12);
  EXPECT_EQ(arm.velocity()[0], 0.0);
}

TEST(Arm, RefusesBadCommands) {
  Arm arm(test_arm(0.0));
  EXPECT_FALSE(arm.command({0, {1.0, 0.0}, 1.0}, 0.0));       // wrong count
  EXPECT_FALSE(arm.command({0, {1.1, 0.0, 0.0}, 1.0}, 0.0));  // out of range
  EXPECT_FALSE(arm.command({0, {std::nan(""), 0.0, 0.0}, 1.0}, 0.0));
  EXPECT_FALSE(arm.command({0, {0.0, 0.0, 0.0}, kInf}, 0.0));
  EXPECT_EQ(arm.refused(), 4u);
}

TEST(Arm, ForwardKinematics) {
  auto spec = test_arm(0.0);
  spec.start_rad = {std::numbers::pi / 2, -std::numbers::pi / 2, 0.0};
  Arm arm(spec);
  const auto p = arm.joint_points();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[1].x, 0.0, 1e-12);
  EXPECT_NEAR(p[1].y, 0.425, 1e-12);
  EXPECT_NEAR(p[2].x, 0.375, 1e-12);
  EXPECT_NEAR(p[2].y, 0.425, 1e-12);
  EXPECT_NEAR(p[3].x, 0.475, 1e-12);
}

// ------------------------------------------------------------ world

TEST(World, GatewaysCutTheirWalls) {
  std::vector<Wall> walls{{"w", {0, 0}, {10, 0}, 0.1, 1.0}};
  std::vector<Gateway> gates{{"D", GatewayKind::kDoor, {}, {3, 0}, 1.0, 0.0, true},
                             {"V", GatewayKind::kDoor, {}, {5, 0}, 1.0, std::numbers::pi / 2, true}};
  const auto cut = cut_gateways(walls, gates);
  ASSERT_EQ(cut.size(), 2u);  // the vertical gateway does not sit along this wall
  EXPECT_NEAR(cut[0].to.x, 2.5, 1e-12);
  EXPECT_NEAR(cut[1].from.x, 3.5, 1e-12);
  EXPECT_NEAR(cut[1].to.x, 10.0, 1e-12);
}

TEST(World, MovingObstaclePaths) {
  MovingObstacle m;
  m.path = {{0, 0}, {2, 0}, {2, 1}};
  m.speed_mps = 1.0;
  m.start_delay_s = 1.0;
  EXPECT_EQ(m.position_at(0.5), (Vec2{0, 0}));
  EXPECT_NEAR(m.position_at(2.5).x, 1.5, 1e-12);
  EXPECT_NEAR(m.position_at(3.5).y, 0.5, 1e-12);
  EXPECT_EQ(m.position_at(10.0), (Vec2{2, 1}));  // stops at the end
  EXPECT_EQ(m.velocity_at(10.0), (Vec2{0, 0}));
  m.loop = true;  // cycle 2 + 1 + sqrt(5)
  const double cycle = 3.0 + std::sqrt(5.0);
  EXPECT_NEAR(m.position_at(1.0 + cycle + 1.5).x, 1.5, 1e-9);
  EXPECT_NEAR(m.velocity_at(1.0 + 0.5).x, 1.0, 1e-12);
}

// ------------------------------------------------------------ loader

void expect_error(const std::string& yaml, int line, const std::string& field) {
  try {
    scenario_from(yaml);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "test.yaml") << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml:" + std::to_string(line)), std::string::npos) << e.what();
  }
}

TEST(Loader, ErrorsNameFileLineAndField) {
  expect_error("world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, radus_m: 1}\n", 3,
               "world.robots[0].radus_m");
  expect_error("world:\n  robots:\n    - {id: r1}\n", 3, "world.robots[0].start");
  expect_error("world:\n  obstacles:\n    - {id: b, shape: cube, pose: {x: 0, y: 0}}\n", 3,
               "world.obstacles[0].shape");
  expect_error("world:\n  obstacles:\n    - {id: b, shape: box, size: [1, -1], pose: {x: 0, y: 0}}\n", 3,
               "world.obstacles[0].size");
  expect_error(
      "world:\n  obstacles:\n    - {id: p, shape: polygon, points: [[0,0],[0,1],[1,0]], pose: {x: 0, y: "
      "0}}\n",
      3, "world.obstacles[0].points");
  expect_error(
      "world:\n  gateways:\n    - {id: D, kind: door, sectors: [A, B], centre: [0, 0], width_m: 1, wall: "
      "vertical}\n",
      3, "world.gateways[0].sectors");
  expect_error("world: {}\nclock: {dt_s: 0}\n", 2, "clock.dt_s");
  expect_error("world: {}\nclock: {mode: fast}\n", 2, "clock.mode");
  expect_error("world: {}\nlockstep: {robots: [r9]}\n", 2, "lockstep.robots");
  expect_error("world:\n  arms:\n    - {id: a, links_m: [1, 1]}\ngoals:\n  - {arm: a, joints_deg: [0]}\n", 5,
               "goals[0].joints_deg");
  expect_error("world: {}\nevents:\n  - {at_step: 3, close_gateway: D9}\n", 3, "events[0].close_gateway");
  expect_error("world: {}\nsurprise: 1\n", 2, "surprise");
  expect_error("world: {}\nend: {step_limit: many}\n", 2, "end.step_limit");
}

TEST(Loader, SafeStopLimits) {
  const Scenario sc = scenario_from(R"(world:
  robots:
    - {id: r1, start: {x: 0, y: 0}, max_accel_mps2: 0.5, command_timeout_s: 0.2, emergency_decel_mps2: 3}
    - {id: r2, start: {x: 5, y: 0}, max_accel_mps2: 4}
  arms:
    - {id: a, links_m: [1, 1], command_timeout_s: 0.15, emergency_decel_dps2: 720}
)");
  EXPECT_DOUBLE_EQ(sc.world.robots[0].command_timeout_s, 0.2);
  EXPECT_DOUBLE_EQ(sc.world.robots[0].emergency_decel_mps2, 3.0);
  EXPECT_DOUBLE_EQ(sc.world.robots[1].command_timeout_s, 0.1);     // the default
  EXPECT_DOUBLE_EQ(sc.world.robots[1].emergency_decel_mps2, 4.0);  // never weaker than nominal
  EXPECT_DOUBLE_EQ(sc.world.arms[0].command_timeout_s, 0.15);
  EXPECT_NEAR(sc.world.arms[0].emergency_decel_radps2, 4 * std::numbers::pi, 1e-12);
  expect_error("world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, emergency_decel_mps2: 0.1}\n", 3,
               "world.robots[0].emergency_decel_mps2");
  expect_error("world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, command_timeout_s: 0}\n", 3,
               "world.robots[0].command_timeout_s");
  expect_error("world:\n  arms:\n    - {id: a, links_m: [1], command_timeout_s: .nan}\n", 3,
               "world.arms[0].command_timeout_s");
}

TEST(Loader, KinematicsPerRobot) {
  const Scenario sc = scenario_from(R"(world:
  robots:
    - {id: omni, start: {x: 0, y: 0}, kinematics: omni, max_accel_mps2: 1.0}
    - {id: diff, start: {x: 5, y: 0}, kinematics: unicycle, max_turn_rate_dps: 45}
    - {id: old, start: {x: 5, y: 5}}
)");
  EXPECT_EQ(sc.world.robots[0].kinematics, Kinematics::kOmni);
  EXPECT_DOUBLE_EQ(sc.world.robots[0].max_turn_rate_radps, 0.0);  // none: described as 0
  EXPECT_EQ(sc.world.robots[1].kinematics, Kinematics::kUnicycle);
  EXPECT_NEAR(sc.world.robots[1].max_turn_rate_radps, std::numbers::pi / 4, 1e-12);
  EXPECT_EQ(sc.world.robots[2].kinematics, Kinematics::kUnicycle);  // unset: the model before the key
  expect_error("world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, kinematics: holonomic}\n", 3,
               "world.robots[0].kinematics");
  expect_error("world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, kinematics: 3}\n", 3,
               "world.robots[0].kinematics");
  expect_error(
      "world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, kinematics: omni, max_turn_rate_dps: 90}\n", 3,
      "world.robots[0].max_turn_rate_dps");
  try {
    scenario_from("world:\n  robots:\n    - {id: r1, start: {x: 0, y: 0}, kinematics: Omni}\n");
    ADD_FAILURE();
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown kinematics 'Omni' (omni or unicycle)"), std::string::npos)
        << e.what();
  }
}

TEST(Loader, YamlSyntaxAndMissingFiles) {
  EXPECT_THROW(scenario_from("world: {\n"), LoadError);
  try {
    load_scenario_file("/nonexistent/scenario.yaml");
    ADD_FAILURE();
  } catch (const LoadError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/scenario.yaml");
  }
}

TEST(Loader, ReadsUnitsAndDefaults) {
  const auto sc = scenario_from(R"(
name: t
world:
  robots:
    - id: r1
      start: {x: 1, y: 2, theta_deg: 90}
      max_turn_rate_dps: 180
  arms:
    - id: a
      links_m: [0.425, 0.375, 0.1]
      joint_limits_deg: [[-90, 90], [-90, 90], [-90, 90]]
      start_deg: [10, 20, 30]
clock: {dt_s: 0.1}
goals:
  - {robot: r1, position: [3, 4], tolerance_m: 0.2}
  - {arm: a, joints_deg: [45, 0, 0], tolerance_deg: 1}
  - {robot: r1, place: R2/desk}
events:
  - {at_s: 1.0, add_obstacle: {id: x, shape: cylinder, radius_m: 0.2, pose: {x: 0, y: 0}}}
  - {at_step: 2, remove_obstacle: x}
)");
  EXPECT_EQ(sc.name, "t");
  EXPECT_NEAR(sc.world.robots[0].start.theta, std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(sc.world.robots[0].max_turn_rate_radps, std::numbers::pi, 1e-12);
  EXPECT_NEAR(sc.world.arms[0].start_rad[2], std::numbers::pi / 6, 1e-12);
  ASSERT_EQ(sc.goals.size(), 3u);
  EXPECT_NEAR(std::get<ArmGoal>(sc.goals[1]).tolerance_rad, std::numbers::pi / 180, 1e-12);
  EXPECT_EQ(std::get<MissionGoal>(sc.goals[2]).place, "R2/desk");
  ASSERT_EQ(sc.events.size(), 2u);
  EXPECT_EQ(sc.events[0].at_step, 2u);  // sorted: at_step 2 first (stable), at_s 1.0 = step 10
  EXPECT_EQ(sc.events[1].at_step, 10u);
}

// ------------------------------------------------------------ goals, end, hash

const char* kGoalScenario = R"(
world:
  robots:
    # One command, valid 50 s, drives it all the way: the driver's
    # command timeout (default 0.1 s) must not stop it here.
    - {id: r1, start: {x: 0, y: 0}, max_speed_mps: 1.0, max_accel_mps2: 10, command_timeout_s: 60}
end: {step_limit: 100}
clock: {dt_s: 0.1}
goals:
  - {robot: r1, position: [1, 0], tolerance_m: 0.05}
)";

TEST(Simulation, GoalsMetEndsTheRun) {
  Simulation sim(scenario_from(kGoalScenario));
  // 0.5 m/s after the first step: 1 m reached after step 20 (0.05 m/step).
  sim.command_robot(0, {0, 0.0, 0.5, 50.0});
  while (!sim.end_reason()) sim.advance();
  EXPECT_EQ(*sim.end_reason(), EndReason::kGoalsMet);
  EXPECT_TRUE(sim.goals()[0].met);
  EXPECT_EQ(sim.goals()[0].met_step, 19u);
  EXPECT_NEAR(sim.robots()[0].path_length(), 0.95, 1e-9);
  auto s = summarize(sim, *sim.end_reason());
  EXPECT_TRUE(s.goals_met);
  s.steps_answered = 17;  // the clock owner's counts
  s.first_answered_step = 2;
  s.startup_wall_s = 0.75;  // and its wall times
  s.stepping_wall_s = 1.5;
  s.barrier_wait_s = 0.25;
  const auto back = summary_from_json(to_json(s));
  EXPECT_EQ(back.steps_answered, 17u);
  EXPECT_EQ(back.first_answered_step, 2u);
  EXPECT_DOUBLE_EQ(back.startup_wall_s, 0.75);
  EXPECT_DOUBLE_EQ(back.stepping_wall_s, 1.5);
  EXPECT_DOUBLE_EQ(back.barrier_wait_s, 0.25);
  EXPECT_EQ(back.state_hash, s.state_hash);
  EXPECT_EQ(back.steps, s.steps);
  EXPECT_EQ(back.end, EndReason::kGoalsMet);
  EXPECT_NEAR(back.robots[0].path_length_m, 0.95, 1e-6);
}

TEST(Simulation, StepAndTimeLimits) {
  {
    Simulation sim(scenario_from(kGoalScenario));
    while (!sim.end_reason()) sim.advance();
    EXPECT_EQ(*sim.end_reason(), EndReason::kStepLimit);
    EXPECT_EQ(sim.step(), 100u);
  }
  {
    auto sc = scenario_from(kGoalScenario);
    sc.end.time_limit_s = 2.0;
    Simulation sim(std::move(sc));
    while (!sim.end_reason()) sim.advance();
    EXPECT_EQ(*sim.end_reason(), EndReason::kTimeLimit);
    EXPECT_EQ(sim.step(), 20u);
  }
}

TEST(Simulation, ScriptedEventsApplyAtTheirStep) {
  auto sc = scenario_from(one_beam_world(R"(
  walls:
    - {id: w, from: [2, -3], to: [2, 3]}
  gateways:
    - {id: D1, kind: door, centre: [2, 0], width_m: 1.0, wall: vertical}
events:
  - {at_step: 3, close_gateway: D1}
)"));
  Simulation sim(std::move(sc));
  RangeScanData scan;
  for (int k = 0; k < 5; ++k) {
    sim.begin_step();
    sim.scan(0, scan);
    EXPECT_EQ(std::isinf(scan.ranges_m[0]), k < 3) << "step " << k;
    sim.advance();
  }
}

std::uint64_t run_hash(double turn) {
  Simulation sim(scenario_from(kGoalScenario));
  for (int k = 0; k < 50; ++k) {
    sim.command_robot(0, {sim.step(), turn, 0.05, 1.0});
    sim.advance();
  }
  return sim.state_hash();
}

TEST(Simulation, StateHashIsDeterministic) {
  EXPECT_EQ(run_hash(0.01), run_hash(0.01));
  EXPECT_NE(run_hash(0.01), run_hash(0.011));
  EXPECT_EQ(Simulation::hex(0x0123456789abcdefull), "0123456789abcdef");
}

}  // namespace
}  // namespace fzm::sim
