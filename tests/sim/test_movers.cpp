// Moving obstacles that are not plain scripts (docs/sim.md, "Moving
// obstacles"): standing times at waypoints, and walkers on the social-force
// model (pedestrians, who keep away from robots, and distracted walkers,
// who do not). The force is checked against hand-computed values; the
// behaviour on small worlds whose outcome is plain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fzm/sim/loader.hpp"
#include "fzm/sim/pedestrians.hpp"
#include "fzm/sim/simulation.hpp"

namespace fzm::sim {
namespace {

Scenario scenario_from(const std::string& yaml) {
  return load_scenario_text(yaml, "test.yaml", ".");
}

// ------------------------------------------------------------ dwell

TEST(MoverDwell, StandsAtEachWaypointForItsTime) {
  // Legs: (0,0) -> (2,0) in 2 s, stand 3 s, back in 2 s, stand 1 s: an 8 s cycle.
  MovingObstacle m;
  m.path = {{0, 0}, {2, 0}};
  m.dwell_s = {1.0, 3.0};
  m.speed_mps = 1.0;
  m.loop = true;
  EXPECT_NEAR(m.position_at(1.0).x, 1.0, 1e-12);
  EXPECT_NEAR(m.velocity_at(1.0).x, 1.0, 1e-12);
  EXPECT_NEAR(m.position_at(3.0).x, 2.0, 1e-12);
  EXPECT_EQ(m.velocity_at(3.0), (Vec2{0, 0}));
  EXPECT_NEAR(m.position_at(4.9).x, 2.0, 1e-12);
  EXPECT_NEAR(m.position_at(6.0).x, 1.0, 1e-12);
  EXPECT_NEAR(m.velocity_at(6.0).x, -1.0, 1e-12);
  EXPECT_NEAR(m.position_at(7.5).x, 0.0, 1e-12);
  EXPECT_EQ(m.velocity_at(7.5), (Vec2{0, 0}));
  EXPECT_NEAR(m.position_at(9.0).x, 1.0, 1e-9);  // the next cycle
}

TEST(MoverDwell, ZeroStandingTimesMoveAsTheScriptWithout) {
  MovingObstacle a;
  a.path = {{0, 0}, {2, 0}, {2, 1}};
  a.speed_mps = 0.7;
  a.loop = true;
  a.start_delay_s = 0.4;
  MovingObstacle b = a;
  b.dwell_s = {0.0, 0.0, 0.0};
  for (double t = 0.0; t < 20.0; t += 0.05) {
    EXPECT_EQ(a.position_at(t), b.position_at(t)) << t;
  }
}

// ------------------------------------------------------------ the force

TEST(SocialForce, RepulsionOfOneNeighbourAsTheFormula) {
  // Standing still with nothing to walk to: only the push of a neighbour
  // 1 m ahead, both of radius 0.25: A exp((0.5 - 1) / B) = 2 exp(-1.25).
  MovingObstacle m;
  m.shape.kind = ShapeKind::kCylinder;
  m.shape.radius_m = 0.25;
  m.path = {{0, 0}};
  m.speed_mps = 1.0;
  MoverState s = initial_mover_state(m);
  const Neighbour n{{1.0, 0.0}, 0.25, {0.0, 0.0}};
  Vec2 a = social_force(m, s, 0.0, {&n, 1}, {});
  EXPECT_NEAR(a.x, -2.0 * std::exp(-1.25), 1e-12);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  // Walking away from it (+x is behind when heading -x; not closing in, so
  // the present separation counts): lambda = 0.3 of the push, plus the
  // relaxation of the velocity (-1, 0) toward 0 over 0.5 s.
  s.velocity = {-1.0, 0.0};
  a = social_force(m, s, 0.0, {&n, 1}, {});
  EXPECT_NEAR(a.x, -0.3 * 2.0 * std::exp(-1.25) + 1.0 / 0.5, 1e-12);
  // Closing in on it from 0.5 m to the side of its path: the closest
  // approach, 0.5 m apart along y, pushes sideways: 2 exp((0.5 - 0.5) / 0.4)
  // = 2, at full weight (standing with nowhere to go, it has no "behind").
  s.velocity = {0.0, 0.0};
  const Neighbour coming{{1.0, 0.5}, 0.25, {-1.0, 0.0}};
  a = social_force(m, s, 0.0, {&coming, 1}, {});
  EXPECT_NEAR(a.x, 0.0, 1e-12);
  EXPECT_NEAR(a.y, -2.0, 1e-12);
}

TEST(SocialForce, DesiredVelocityTowardTheWaypointAndWallsPush) {
  MovingObstacle m;
  m.shape.kind = ShapeKind::kCylinder;
  m.shape.radius_m = 0.25;
  m.path = {{0, 0}, {3, 4}};
  m.speed_mps = 1.0;
  const MoverState s = initial_mover_state(m);
  // From rest toward (3, 4)/5 at 1 m/s over tau = 0.5 s.
  Vec2 a = social_force(m, s, 0.0, {}, {});
  EXPECT_NEAR(a.x, 0.6 / 0.5, 1e-12);
  EXPECT_NEAR(a.y, 0.8 / 0.5, 1e-12);
  // A wall 0.5 m below: 3 exp((0.25 - 0.5) / 0.1) upward, on top.
  Body wall;
  wall.kind = BodyKind::kWall;
  wall.shape.kind = ShapeKind::kBox;
  wall.shape.size_x_m = 10.0;
  wall.shape.size_y_m = 0.1;
  wall.pose = {0.0, -0.55, 0.0};
  const Body* statics[] = {&wall};
  a = social_force(m, s, 0.0, {}, statics);
  EXPECT_NEAR(a.x, 1.2, 1e-9);
  EXPECT_NEAR(a.y, 1.6 + 3.0 * std::exp(-0.25 / 0.1), 1e-9);
  // Before its start delay it wants to stand.
  m.start_delay_s = 1.0;
  a = social_force(m, s, 0.5, {}, {});
  EXPECT_EQ(a, (Vec2{0.0, 0.0}));
}

// ------------------------------------------------------------ walkers in a world

// A robot standing at (2.5, 0) (no command: it stays) and walkers.
std::string standing_robot(const std::string& walkers) {
  return R"(
world:
  resolution_m: 0.05
  robots:
    - id: r1
      start: {x: 2.5, y: 0, theta_deg: 0}
      radius_m: 0.35
      sensors: {count: 4, max_range_m: 5}
  moving_obstacles:
)" + walkers;
}

struct Walk {
  double min_gap_to_robot = 1e9;
  Vec2 end;
  double top_speed = 0.0;
  std::uint32_t collisions = 0;
  std::uint64_t hash = 0;
};

Walk walk(const std::string& yaml, int steps) {
  Simulation sim(scenario_from(yaml));
  Walk w;
  for (int k = 0; k < steps; ++k) {
    sim.advance();
    const MoverState& s = sim.movers().at(0);
    w.min_gap_to_robot = std::min(w.min_gap_to_robot, norm(s.position - Vec2{2.5, 0.0}) - 0.35 - 0.25);
    w.top_speed = std::max(w.top_speed, norm(s.velocity));
  }
  w.end = sim.movers().at(0).position;
  w.collisions = sim.collision_count();
  w.hash = sim.state_hash();
  return w;
}

TEST(Pedestrian, WalksToItsGoalWithinItsSpeedLimit) {
  const Walk w = walk(standing_robot(R"(
    - {id: p, shape: cylinder, radius_m: 0.25, behavior: pedestrian, path: [[0, 3], [5, 3]], speed_mps: 1.0}
)"),
                      200);
  EXPECT_LT(norm(w.end - Vec2{5.0, 3.0}), 0.5);
  EXPECT_LE(w.top_speed, 1.3 + 1e-9);
  EXPECT_GT(w.top_speed, 0.9);
}

TEST(Pedestrian, StepsAroundAStandingRobotADistractedWalkerDoesNot) {
  // Both walk straight at the robot (2 cm off its centre line).
  const std::string path = "path: [[0, 0.02], [5, 0.02]], speed_mps: 1.0}\n";
  const Walk aware = walk(
      standing_robot("    - {id: p, shape: cylinder, radius_m: 0.25, behavior: pedestrian, " + path), 200);
  EXPECT_EQ(aware.collisions, 0u);
  EXPECT_GT(aware.min_gap_to_robot, 0.0);
  EXPECT_LT(norm(aware.end - Vec2{5.0, 0.02}), 0.5);  // and gets there
  const Walk distracted = walk(
      standing_robot("    - {id: p, shape: cylinder, radius_m: 0.25, behavior: distracted, " + path), 200);
  EXPECT_GE(distracted.collisions, 1u);
  EXPECT_LT(distracted.min_gap_to_robot, 0.0);
}

TEST(Pedestrian, TwoWalkersHeadOnPassEachOther) {
  Simulation sim(scenario_from(R"(
world:
  resolution_m: 0.05
  moving_obstacles:
    - {id: a, shape: cylinder, radius_m: 0.25, behavior: pedestrian, path: [[0, 0], [6, 0]], speed_mps: 1.0}
    - {id: b, shape: cylinder, radius_m: 0.25, behavior: pedestrian, path: [[6, 0.05], [0, 0.05]], speed_mps: 1.0}
)"));
  double closest = 1e9;
  for (int k = 0; k < 240; ++k) {
    sim.advance();
    closest = std::min(closest, norm(sim.movers()[0].position - sim.movers()[1].position));
  }
  EXPECT_GT(closest, 0.5);  // never touched (two radii)
  EXPECT_TRUE(sim.movers()[0].done);
  EXPECT_TRUE(sim.movers()[1].done);
}

TEST(Pedestrian, KeepsOffAWallItWalksAlong) {
  Simulation sim(scenario_from(R"(
world:
  resolution_m: 0.05
  walls:
    - {id: w, from: [-1, -0.35], to: [7, -0.35]}
  moving_obstacles:
    - {id: p, shape: cylinder, radius_m: 0.25, behavior: pedestrian, path: [[0, 0], [6, 0]], speed_mps: 1.2}
)"));
  // The wall's face is at y = -0.30 (thickness 0.1): 5 cm of room at the start.
  double lowest = 1e9;
  for (int k = 0; k < 200; ++k) {
    sim.advance();
    lowest = std::min(lowest, sim.movers()[0].position.y - 0.25);
  }
  EXPECT_GT(lowest, -0.30);
  EXPECT_TRUE(sim.movers()[0].done);  // its goal reached (within 0.5 m)
}

TEST(Pedestrian, RunsAreRepeatable) {
  const std::string yaml = standing_robot(R"(
    - {id: p, shape: cylinder, radius_m: 0.25, behavior: pedestrian, path: [[0, 0.1], [5, 0]], speed_mps: 0.8, loop: true}
    - {id: q, shape: cylinder, radius_m: 0.25, behavior: distracted, path: [[5, 1], [0, -1]], speed_mps: 1.1, loop: true, dwell_s: [1, 2]}
)");
  const Walk a = walk(yaml, 400), b = walk(yaml, 400);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.end, b.end);
}

// ------------------------------------------------------------ the loader

void expect_error(const std::string& yaml, const std::string& field, const std::string& words) {
  try {
    scenario_from(yaml);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(MoverLoader, ReadsBehaviourAndStandingTimes) {
  const Scenario s = scenario_from(standing_robot(R"(
    - {id: p, shape: cylinder, radius_m: 0.25, behavior: distracted, path: [[0, 0], [1, 0]], dwell_s: [0, 2.5], speed_mps: 1}
)"));
  const MovingObstacle& m = s.world.moving_obstacles.at(0);
  EXPECT_EQ(m.behavior, MoverBehavior::kDistracted);
  EXPECT_EQ(m.dwell_s, (std::vector<double>{0.0, 2.5}));
}

TEST(MoverLoader, RefusesWhatItCannotMove) {
  expect_error(standing_robot(R"(
    - {id: p, shape: cylinder, radius_m: 0.25, behavior: jogger, path: [[0, 0], [1, 0]], speed_mps: 1}
)"),
               "behavior", "unknown behavior 'jogger'");
  expect_error(standing_robot(R"(
    - {id: p, shape: box, size: [0.5, 0.5], behavior: pedestrian, path: [[0, 0], [1, 0]], speed_mps: 1}
)"),
               "shape", "a pedestrian is a cylinder");
  expect_error(standing_robot(R"(
    - {id: p, shape: cylinder, radius_m: 0.25, path: [[0, 0], [1, 0]], dwell_s: [1], speed_mps: 1}
)"),
               "dwell_s", "one standing time per waypoint (2), has 1");
  expect_error(standing_robot(R"(
    - {id: p, shape: cylinder, radius_m: 0.25, path: [[0, 0], [1, 0]], dwell_s: [1, -2], speed_mps: 1}
)"),
               "dwell_s", "standing times must be in");
}

}  // namespace
}  // namespace fzm::sim
