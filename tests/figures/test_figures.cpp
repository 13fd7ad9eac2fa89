// fzm_figures: scenes drawn and read back; the msg builder.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "fzm/figures/from_msg.hpp"
#include "fzm/figures/mobile.hpp"
#include "png.hpp"

namespace fzm::figures {
namespace {

namespace fs = std::filesystem;
using testing::Png;

fs::path temp_png(const std::string& name) {
  return fs::temp_directory_path() / ("fzm-figures-" + std::to_string(::getpid()) + "-" + name + ".png");
}

// A 10 x 6 m hall, a box in the middle, a robot going along y = 1 at
// increasing speed, a door on the east wall closed.
MobileScene hall() {
  MobileScene s;
  s.title = "hall";
  s.bodies.push_back({BodyKind::kWall, box({5, 0}, 10, 0.1), "wall/south"});
  s.bodies.push_back({BodyKind::kWall, box({5, 6}, 10, 0.1), "wall/north"});
  s.bodies.push_back({BodyKind::kWall, box({0, 3}, 0.1, 6), "wall/west"});
  s.bodies.push_back({BodyKind::kObstacle, box({5, 4}, 1.0, 1.0), "obstacle/box"});
  s.bodies.push_back({BodyKind::kDoorLeaf, box({10, 3}, 0.1, 1.2), "gateway/D"});
  s.gateways.push_back({"D", {10, 3}, M_PI / 2, 1.2, true, false, 40});
  RobotPath r;
  r.id = "r1";
  r.radius_m = 0.3;
  for (int k = 0; k <= 80; ++k)
    r.samples.push_back({static_cast<std::uint64_t>(k), {1 + 0.1 * k, 1}, 0, k / 80.0});
  r.goal = Point{9, 1};
  r.goal_tolerance_m = 0.2;
  s.robots.push_back(r);
  MovingTrace t;
  t.id = "walker";
  for (int k = 0; k < 5; ++k) {
    t.steps.push_back(static_cast<std::uint64_t>(10 * k));
    t.footprints.push_back(circle({2, 2 + 0.5 * k}, 0.2));
  }
  s.moving.push_back(t);
  return s;
}

TEST(Figures, SpeedScaleRunsBlueToRed) {
  const Rgb slow = speed_colour(0, 1), fast = speed_colour(1, 1), over = speed_colour(5, 1);
  EXPECT_GT(slow.b, slow.r);
  EXPECT_GT(fast.r, fast.b);
  EXPECT_DOUBLE_EQ(over.r, fast.r);
  const Rgb none = speed_colour(0.5, 0);  // no scale: everything "stopped"
  EXPECT_DOUBLE_EQ(none.b, slow.b);
}

TEST(Figures, FootprintsEvenlySpacedInStepWithEnds) {
  std::vector<PathSample> s;
  for (std::uint64_t k = 0; k <= 100; ++k) s.push_back({k, {}, 0, 0});
  EXPECT_EQ(footprint_indices(s, 5), (std::vector<std::size_t>{0, 25, 50, 75, 100}));
  EXPECT_EQ(footprint_indices(s, 1), (std::vector<std::size_t>{100}));
  EXPECT_TRUE(footprint_indices({}, 5).empty());
}

TEST(Figures, ViewportKeepsAspectAndPutsYUp) {
  Bounds b;
  b.add({0, 0});
  b.add({10, 5});
  const Viewport v = Viewport::fit(b, 1000, 600, 20, 40);
  // 960 px for 10 m, 520 px for 5 m: the width limits, 96 px/m.
  EXPECT_DOUBLE_EQ(v.scale, 96.0);
  const Point lo = v.to_pixel({0, 0}), hi = v.to_pixel({10, 5});
  EXPECT_DOUBLE_EQ(hi.x - lo.x, 960.0);
  EXPECT_DOUBLE_EQ(lo.y - hi.y, 480.0);  // y up
  EXPECT_THROW(Viewport::fit(Bounds{}, 1000, 600), FigureError);
}

TEST(Figures, PathObstaclesAndDoorAreWhereTheSceneSaysTheyAre) {
  const MobileScene s = hall();
  MobileOptions o;
  o.width_px = 900;
  o.height_px = 700;
  const auto file = temp_png("hall");
  write_png(s, file, o);
  const Png png(file);
  ASSERT_EQ(png.width(), 900);
  ASSERT_EQ(png.height(), 700);
  const Viewport v = viewport(s, o);
  // Along the path: the speed colour of that stretch (slow blue-ish at the
  // start, fast red-ish near the end).
  const Point slow = v.to_pixel({2.05, 1}), fast = v.to_pixel({8.55, 1});
  const auto a = png.at(slow.x, slow.y), b = png.at(fast.x, fast.y);
  EXPECT_TRUE(a.coloured()) << a.r << "," << a.g << "," << a.b;
  EXPECT_TRUE(b.coloured()) << b.r << "," << b.g << "," << b.b;
  EXPECT_GT(a.b, a.r);
  EXPECT_GT(b.r, b.b);
  // The box grey, the floor white, the closed door's leaf red.
  const Point box_c = v.to_pixel({5, 4}), floor = v.to_pixel({7, 4.5}), door = v.to_pixel({10, 3.2});
  EXPECT_TRUE(png.at(box_c.x, box_c.y).grey());
  EXPECT_TRUE(png.at(floor.x, floor.y).white());
  const auto d = png.at(door.x, door.y);
  EXPECT_GT(d.r, 150);
  EXPECT_LT(d.g, 100);
  // The start marker green.
  const Point start = v.to_pixel({1, 1});
  const auto st = png.at(start.x, start.y);
  EXPECT_GT(st.g, st.r);
  EXPECT_GT(st.g, st.b);
  fs::remove(file);
}

TEST(Figures, ARegionZoomsIn) {
  MobileScene s = hall();
  MobileOptions o;
  Bounds r;
  r.add({0, 0});
  r.add({4, 3});
  o.region = r;
  const Viewport full = viewport(s), zoom = viewport(s, o);
  EXPECT_GT(zoom.scale, 2 * full.scale);
}

TEST(Figures, RefusesWhatItCannotDraw) {
  EXPECT_THROW(write_png(MobileScene{}, temp_png("empty")), FigureError);
  MobileOptions tiny;
  tiny.width_px = 50;
  EXPECT_THROW(write_png(hall(), temp_png("tiny"), tiny), FigureError);
  EXPECT_THROW(write_png(hall(), "/proc/no/such/dir/x.png"), FigureError);
}

msg::Obstacle obstacle(const std::string& id, msg::ShapeKind shape, double x, double y, bool moving) {
  msg::Obstacle o;
  o.id(id);
  o.shape(shape);
  o.pose().x_m(x);
  o.pose().y_m(y);
  o.size_x_m(2);
  o.size_y_m(1);
  o.radius_m(0.25);
  o.moving(moving);
  return o;
}

TEST(FiguresFromMsg, FootprintsInTheWorld) {
  msg::Obstacle b = obstacle("obstacle/b", msg::SHAPE_BOX, 1, 2, false);
  b.pose().theta_rad(M_PI / 2);
  const Shape s = footprint(b);
  ASSERT_EQ(s.polygon.size(), 4u);
  EXPECT_NEAR(s.polygon[0].x, 1.5, 1e-12);  // (-1, -0.5) turned a quarter: (0.5, -1)
  EXPECT_NEAR(s.polygon[0].y, 1.0, 1e-12);
  msg::Obstacle p = obstacle("obstacle/p", msg::SHAPE_POLYGON, 3, 0, false);
  msg::Point2D q;
  q.x_m(1);
  q.y_m(0);
  p.polygon().push_back(q);
  EXPECT_NEAR(footprint(p).polygon.at(0).x, 4, 1e-12);
  EXPECT_DOUBLE_EQ(footprint(obstacle("c", msg::SHAPE_CYLINDER, 0, 0, true)).radius_m, 0.25);
  EXPECT_EQ(body_kind("wall/w1.2"), BodyKind::kWall);
  EXPECT_EQ(body_kind("gateway/D7"), BodyKind::kDoorLeaf);
  EXPECT_EQ(body_kind("obstacle/box"), BodyKind::kObstacle);
}

TEST(FiguresFromMsg, BuilderKeepsTheNewestWorldTracesAndOneSamplePerStep) {
  MobileRunBuilder run;
  run.set_robot("r1", 0.4);
  run.set_goal("r1", {5, 5}, 0.3);
  for (std::uint64_t step : {0u, 10u, 20u}) {
    msg::WorldObstacles w;
    w.step(step);
    w.obstacles().push_back(obstacle("wall/s", msg::SHAPE_BOX, 0, 0, false));
    if (step < 20) w.obstacles().push_back(obstacle("obstacle/crate", msg::SHAPE_BOX, 3, 3, false));
    w.obstacles().push_back(
        obstacle("obstacle/walker", msg::SHAPE_CYLINDER, 0.1 * static_cast<double>(step), 1, true));
    msg::GatewayState g;
    g.id("D7");
    g.kind(msg::GATEWAY_DOOR);
    g.open(step < 10);
    w.gateways().push_back(g);
    run.add(w);
  }
  for (std::uint64_t k : {0u, 1u, 1u, 2u}) {
    msg::MobileState m;
    m.robot_id("r1");
    m.step(k);
    m.pose().x_m(static_cast<double>(k));
    m.speed_mps(0.1 * static_cast<double>(k));
    run.add(m);
  }
  msg::CollisionEvent e;
  e.position().x_m(7);
  run.add(e);
  const MobileScene s = run.scene("t", "c");
  ASSERT_EQ(s.bodies.size(), 1u);  // the crate was removed by step 20
  EXPECT_EQ(s.bodies[0].kind, BodyKind::kWall);
  ASSERT_EQ(s.moving.size(), 1u);
  EXPECT_EQ(s.moving[0].footprints.size(), 3u);
  EXPECT_DOUBLE_EQ(s.moving[0].footprints.back().centre.x, 2.0);
  ASSERT_EQ(s.gateways.size(), 1u);
  EXPECT_FALSE(s.gateways[0].open);
  EXPECT_EQ(s.gateways[0].closed_at_step, std::optional<std::uint64_t>(10));
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_EQ(s.robots[0].samples.size(), 3u);
  EXPECT_DOUBLE_EQ(s.robots[0].radius_m, 0.4);
  ASSERT_TRUE(s.robots[0].goal);
  EXPECT_DOUBLE_EQ(s.robots[0].goal->x, 5);
  ASSERT_EQ(s.collisions.size(), 1u);
  EXPECT_EQ(s.title, "t");
}

// fzm/nav/tracks in a figure: the moving tracks of every 10th step, drawn
// teal where the scene says (the ring's stroke 3.5 px from its centre).
TEST(FiguresFromMsg, MovingTracksOfEveryTenthStepAreDrawnTeal) {
  MobileRunBuilder run;
  run.set_robot("r1", 0.35);
  for (std::uint64_t step = 0; step < 25; ++step) {
    msg::MobileState m;
    m.robot_id("r1");
    m.step(step);
    m.pose().x_m(0.1 * static_cast<double>(step));
    m.pose().y_m(1.0);
    run.add(m);
    msg::TrackedObstacles t;
    t.robot_id("r1");
    t.step(step);
    msg::TrackedObstacle walker;
    walker.id(7);
    walker.position().x_m(4.0 - 0.1 * static_cast<double>(step));
    walker.position().y_m(3.0);
    walker.vx_mps(-2.0);
    walker.moving(true);
    msg::TrackedObstacle wall;  // a track that does not move: not drawn
    wall.id(2);
    wall.position().x_m(1.0);
    wall.position().y_m(4.0);
    t.tracks().push_back(walker);
    t.tracks().push_back(wall);
    run.add(t);
  }
  const MobileScene s = run.scene("tracks");
  ASSERT_EQ(s.tracks.size(), 3u);  // steps 0, 10, 20; the walker only
  EXPECT_EQ(s.tracks[1].step, 10u);
  EXPECT_EQ(s.tracks[1].id, 7u);
  EXPECT_DOUBLE_EQ(s.tracks[1].position.x, 3.0);
  EXPECT_DOUBLE_EQ(s.tracks[1].velocity.x, -2.0);
  MobileOptions o;
  o.region = Bounds{};
  o.region->add({-1, -1});
  o.region->add({6, 5});
  const auto file = temp_png("tracks");
  write_png(s, file, o);
  const Png png(file);
  const Viewport v = viewport(s, o);
  // The velocity line runs 2 m west of the step-10 mark: its midpoint.
  const Point mid = v.to_pixel({2.0, 3.0});
  const auto c = png.at(mid.x, mid.y);
  EXPECT_GT(c.g, c.r + 40) << c.r << "," << c.g << "," << c.b;
  EXPECT_GT(c.b, c.r + 40) << c.r << "," << c.g << "," << c.b;
  // Nothing where the static track was.
  const Point wall = v.to_pixel({1.0, 4.0});
  EXPECT_TRUE(png.at(wall.x, wall.y).white());
  fs::remove(file);
}

}  // namespace
}  // namespace fzm::figures
