// Issue 15, "one typo hangs the simulator": a wall coordinate of 6e6
// instead of 6 (or 2^31, 1e308), an obstacle 1.2e6 m wide, an object at
// y = 1.3e301 made fzm-sim loop in WorldModel::build_octree until killed;
// a goal at -9.2e18 m, a robot starting outside the walls or a footprint of
// 9.2e18 m were accepted. Each is now refused by the loader at its line
// (docs/sim.md, "Limits"), and the OctoMap build itself is bounded and
// cancellable whatever reaches it. Each test here hung or passed silently
// on d6b2bc5.
#include <gtest/gtest.h>

#include <chrono>
#include <stop_token>
#include <string>

#include "fzm/sim/loader.hpp"
#include "fzm/sim/simulation.hpp"
#include "fzm/sim/world_model.hpp"

namespace fzm::sim {
namespace {

// A 10 x 8 m hall, one box, one robot; `extra` is spliced in at the end.
std::string hall(const std::string& wall_east_x = "10", const std::string& extra = "") {
  return "name: hall\n"                              // 1
         "walls:\n"                                  // 2
         "  - {id: s, from: [0, 0], to: [10, 0]}\n"  // 3
         "  - {id: n, from: [0, 8], to: [10, 8]}\n"  // 4
         "  - {id: w, from: [0, 0], to: [0, 8]}\n"   // 5
         "  - {id: e, from: [" +
         wall_east_x +
         ", 0], to: [10, 8]}\n"                                           // 6
         "obstacles:\n"                                                   // 7
         "  - {id: box, shape: box, size: [1, 1], pose: {x: 5, y: 4}}\n"  // 8
         "robots:\n"                                                      // 9
         "  - {id: r1, start: {x: 2, y: 2}}\n" +                          // 10
         extra;
}

// The LoadError of `text` as a world file (fails the test if it loads).
LoadError world_error(const std::string& text) {
  try {
    load_world_text(text, "w.yaml");
  } catch (const LoadError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return LoadError("", 0, "", "");
}

LoadError scenario_error(const std::string& text) {
  try {
    load_scenario_text(text, "s.yaml", ".");
  } catch (const LoadError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return LoadError("", 0, "", "");
}

TEST(WorldLimits, TheHallLoads) {
  EXPECT_NO_THROW(load_world_text(hall(), "w.yaml"));
}

TEST(WorldLimits, HugeWallCoordinatesAreRefusedAtTheirLine) {
  for (const char* x : {"6e6", "2147483648", "1e308", "-1e308", "10000.5"}) {
    const LoadError e = world_error(hall(x));
    EXPECT_EQ(e.line(), 6) << x << ": " << e.what();
    EXPECT_EQ(e.field(), "walls[3].from[0]") << e.what();
    EXPECT_NE(e.problem().find("10000 m"), std::string::npos) << e.what();
  }
}

TEST(WorldLimits, HugeObstaclesAndFarObjectsAreRefused) {
  const std::string wide = "  - {id: slab, shape: box, size: [1.2e6, 1], pose: {x: 5, y: 6}}\n";
  std::string text = hall();
  text.insert(text.find("robots:"), wide);
  LoadError e = world_error(text);
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.field(), "obstacles[1].size[0]") << e.what();

  text = hall();
  text.insert(text.find("robots:"), "  - {id: post, shape: cylinder, radius_m: 1e7, pose: {x: 5, y: 6}}\n");
  e = world_error(text);
  EXPECT_EQ(e.field(), "obstacles[1].radius_m") << e.what();

  text = hall(
      "10",
      "sectors: [{id: R, kind: room, outline: [[0, 0], [10, 0], [10, 8]]}]\n"
      "objects:\n"
      "  - {id: desk, sector: R, shape: box, size: [1, 1], pose: {x: 3, y: 1.3e301}, place: {x: 3, y: 5}}\n");
  e = world_error(text);
  EXPECT_EQ(e.line(), 13);
  EXPECT_EQ(e.field(), "objects[0].pose.y") << e.what();
}

TEST(WorldLimits, AnOctoMapTooCostlyIsRefusedAtTheBody) {
  // Inside the coordinate limits, but 1.5 km x 1.5 km of voxels at 5 cm.
  std::string text = hall();
  text.insert(text.find("robots:"), "  - {id: field, shape: box, size: [1500, 1500], pose: {x: 5, y: 4}}\n");
  LoadError e = world_error(text);
  EXPECT_EQ(e.line(), 9);
  EXPECT_EQ(e.field(), "obstacles[1]") << e.what();
  EXPECT_NE(e.problem().find("voxel visits"), std::string::npos) << e.what();
  // 4 km: beyond what the OctoMap's 16-bit keys reach at 5 cm (it wrapped round).
  text = hall();
  text.insert(text.find("robots:"), "  - {id: field, shape: box, size: [4000, 1], pose: {x: 5, y: 4}}\n");
  e = world_error(text);
  EXPECT_EQ(e.field(), "obstacles[1]") << e.what();
  EXPECT_NE(e.problem().find("beyond the OctoMap"), std::string::npos) << e.what();
}

TEST(WorldLimits, AFootprintOf9e18IsRefused) {
  const LoadError e = world_error(hall("10", "").replace(hall().find("start: {x: 2, y: 2}}"), 20,
                                                         "start: {x: 2, y: 2}, radius_m: 9.2e18}"));
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.field(), "robots[0].radius_m") << e.what();
}

TEST(WorldLimits, ARobotStartsInsideTheWallsAndOutsideObstacles) {
  std::string outside = hall();
  outside.replace(outside.find("{x: 2, y: 2}"), 12, "{x: 20, y: 2}");
  LoadError e = world_error(outside);
  EXPECT_EQ(e.line(), 10);
  EXPECT_EQ(e.field(), "robots[0].start") << e.what();
  EXPECT_NE(e.problem().find("outside the walls"), std::string::npos) << e.what();

  std::string in_box = hall();
  in_box.replace(in_box.find("{x: 2, y: 2}"), 12, "{x: 5.2, y: 4.1}");
  e = world_error(in_box);
  EXPECT_EQ(e.field(), "robots[0].start") << e.what();
  EXPECT_NE(e.problem().find("inside obstacle 'box'"), std::string::npos) << e.what();

  std::string in_wall = hall();
  in_wall.replace(in_wall.find("{x: 2, y: 2}"), 12, "{x: 0.02, y: 2}");
  e = world_error(in_wall);
  EXPECT_NE(e.problem().find("inside wall 'w'"), std::string::npos) << e.what();
}

std::string scenario(const std::string& tail) {
  std::string world = hall();
  // Indent the world under `world:`.
  std::string indented;
  for (std::size_t from = 0; from < world.size();) {
    const auto eol = world.find('\n', from);
    indented += "  " + world.substr(from, eol - from + 1);
    from = eol + 1;
  }
  return "world:\n" + indented + tail;  // the world takes lines 2-11
}

TEST(ScenarioLimits, GoalsLieInsideTheWorldAndOutsideObstacles) {
  EXPECT_NO_THROW(load_scenario_text(scenario("goals:\n  - {robot: r1, position: [8, 6]}\n"), "s.yaml", "."));
  LoadError e = scenario_error(scenario("goals:\n  - {robot: r1, position: [-9.2e18, 6]}\n"));
  EXPECT_EQ(e.line(), 13);
  EXPECT_EQ(e.field(), "goals[0].position[0]") << e.what();
  e = scenario_error(scenario("goals:\n  - {robot: r1, position: [30, 6]}\n"));
  EXPECT_EQ(e.field(), "goals[0].position") << e.what();
  EXPECT_NE(e.problem().find("outside the walls"), std::string::npos) << e.what();
  e = scenario_error(scenario("goals:\n  - {robot: r1, position: [5, 4]}\n"));
  EXPECT_NE(e.problem().find("inside obstacle 'box'"), std::string::npos) << e.what();
}

TEST(ScenarioLimits, StartsLieInsideTheWorldAndOutsideObstacles) {
  LoadError e = scenario_error(scenario("starts:\n  - {robot: r1, pose: {x: 5, y: 4.3}}\n"));
  EXPECT_EQ(e.line(), 13);
  EXPECT_EQ(e.field(), "starts[0].pose") << e.what();
  EXPECT_NE(e.problem().find("inside obstacle 'box'"), std::string::npos) << e.what();
  e = scenario_error(scenario("starts:\n  - {robot: r1, pose: {x: -3, y: 4}}\n"));
  EXPECT_NE(e.problem().find("outside the walls"), std::string::npos) << e.what();
}

TEST(ScenarioLimits, ClockAndEventTimesAreBounded) {
  LoadError e = scenario_error(scenario("clock: {dt_s: 1e-300}\n"));
  EXPECT_EQ(e.field(), "clock.dt_s") << e.what();
  e = scenario_error(scenario("clock: {dt_s: .nan}\n"));
  EXPECT_EQ(e.field(), "clock.dt_s") << e.what();
  // 1e300 s / dt overflowed the step number (llround).
  e = scenario_error(scenario("events:\n  - {at_s: 1e300, remove_obstacle: box}\n"));
  EXPECT_EQ(e.field(), "events[0].at_s") << e.what();
  e = scenario_error(scenario("end: {time_limit_s: 1e300}\n"));
  EXPECT_EQ(e.field(), "end.time_limit_s") << e.what();
}

// What arrives while running (a world command over DDS) is held to the
// same limits as a file.
TEST(WorldChanges, AddedAndMovedObstaclesAreBounded) {
  Simulation sim(load_scenario_text(scenario(""), "s.yaml", "."));
  Obstacle far;
  far.id = "far";
  far.shape.kind = ShapeKind::kBox;
  far.shape.size_x_m = far.shape.size_y_m = 1.0;
  far.pose = {1e308, 0.0, 0.0};
  EXPECT_EQ(sim.apply(AddObstacle{far}), "pose outside +-10 km");
  Obstacle wide = far;
  wide.pose = {5.0, 6.0, 0.0};
  wide.shape.size_x_m = 1.2e6;
  EXPECT_EQ(sim.apply(AddObstacle{wide}), "obstacle larger than 10 km");
  EXPECT_EQ(sim.apply(MoveObstacle{"box", {6e6, 4.0, 0.0}}), "pose outside +-10 km");
  EXPECT_EQ(sim.apply(MoveObstacle{"box", {5.0, 6.0, 0.0}}), std::nullopt);
}

Body static_box(const std::string& name, double x, double y, double size) {
  Body b;
  b.name = name;
  b.kind = BodyKind::kObstacle;
  b.shape.kind = ShapeKind::kBox;
  b.shape.size_x_m = size;
  b.shape.size_y_m = size;
  b.shape.height_m = 1.0;
  b.pose = {x, y, 0.0};
  b.static_geometry = true;
  return b;
}

// What passes no loader (a test, a tool, a body built in code) is bounded
// too: d6b2bc5 looped for ever here (x += 0.05 does not advance at 1e308).
TEST(OctreeBuild, HugeBodiesAreRefusedBeforeAnyWork) {
  for (const double at : {6e6, 1e308}) {
    WorldModel model(0.05, 0.4);
    model.add(static_box("obstacle/far", at, 0.0, 1.0));
    model.add(static_box("obstacle/wide", 0.0, 0.0, 1.2e6));
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW(model.build_octree(), OctreeTooLarge);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
    EXPECT_EQ(model.octree(), nullptr);
  }
  // One box is a few columns wherever it is, but at 1.3e301 (or 2 km at
  // 5 cm) no voxel key can hold it: refused, not wrapped round.
  for (const double y : {1.3e301, 2000.0}) {
    WorldModel far(0.05, 0.4);
    far.add(static_box("obstacle/far", 0.0, y, 1.0));
    EXPECT_THROW(far.build_octree(), OctreeTooLarge) << y;
  }
}

TEST(OctreeBuild, IsCancellable) {
  WorldModel model(0.05, 0.4);
  model.add(static_box("obstacle/a", 0.0, 0.0, 2.0));
  std::stop_source stop;
  stop.request_stop();
  EXPECT_FALSE(model.build_octree(stop.get_token()));
  EXPECT_EQ(model.octree(), nullptr);
  // Still to be built: a later call without a stop request builds it.
  EXPECT_TRUE(model.build_octree());
  ASSERT_NE(model.octree(), nullptr);
  EXPECT_GT(model.octree_leaves(), 0u);
}

// fzm-sim passes its shutdown request down (SimNode::configure): a SIGTERM
// while a large world's OctoMap is being built ends the start-up.
TEST(OctreeBuild, ASimulationStoppedWhileBuildingThrows) {
  std::stop_source stop;
  stop.request_stop();
  EXPECT_THROW(Simulation(load_scenario_text(scenario(""), "s.yaml", "."), stop.get_token()),
               SimulationStopped);
  Simulation built(load_scenario_text(scenario(""), "s.yaml", "."), std::stop_source().get_token());
  EXPECT_NE(built.model().octree(), nullptr);
}

TEST(OctreeBuild, CostIsTheBoundingBoxColumnsTimesLayers) {
  Shape box;
  box.kind = ShapeKind::kBox;
  box.size_x_m = 1.0;
  box.size_y_m = 1.0;
  box.height_m = 1.0;
  // 1 m square at 0.1 m, aligned off the grid: 11 x 11 columns, 4 layers up to 0.4 m.
  EXPECT_EQ(octree_cost(box, {0.05, 0.05, 0.0}, 0.1, 0.4), 11u * 11u * 5u);
  EXPECT_EQ(octree_cost(box, {1e308, 0.0, 0.0}, 0.05, 0.4), std::numeric_limits<std::uint64_t>::max());
}

}  // namespace
}  // namespace fzm::sim
