// The navigator core without DDS: scan reduction, the sign conventions, the
// controller bindings (Eq. (11) through them), the per-step limits, arrival,
// stuck detection and the escape switch — each against values worked out
// by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "fzm/navigator/behavior.hpp"
#include "fzm/navigator/conventions.hpp"
#include "fzm/navigator/navigator.hpp"
#include "fzm/navigator/progress.hpp"
#include "fzm/navigator/scan.hpp"
#include "test_models.hpp"

namespace fzm::navigator {
namespace {

using testing::seek_controllers;
using testing::test_params;
constexpr double kPi = std::numbers::pi;
constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr float kNaNF = std::numeric_limits<float>::quiet_NaN();

ScanView ring(const std::vector<float>& r, double angle_min = 0.0) {
  ScanView s;
  s.angle_min_rad = angle_min;
  s.angle_increment_rad = 2 * kPi / static_cast<double>(r.size());
  s.range_min_m = 0.02;
  s.range_max_m = 5.0;
  s.ranges_m = r;
  return s;
}

// ------------------------------------------------------------------ scan

// 8 beams, 45 deg apart from 0: the nearest inside 1.5 m is beam 2 (0.8 m
// at +90 deg); 0.8 < 1.2 < 1.5, NaN skipped, inf is "no return".
TEST(NavScan, NearestInsideTheCylinder) {
  const std::vector<float> r{kInfF, 2.0f, 0.8f, kInfF, 1.2f, kNaNF, kInfF, 3.0f};
  const auto n = nearest_obstacle(ring(r), 1.5);
  ASSERT_TRUE(n.detected);
  EXPECT_EQ(n.beam, 2u);
  EXPECT_DOUBLE_EQ(n.distance_m, static_cast<double>(0.8f));
  EXPECT_DOUBLE_EQ(n.angle_rad, kPi / 2);
}

TEST(NavScan, NothingInsideTheCylinderIsFar) {
  const std::vector<float> r{2.0f, 3.0f, kInfF, kNaNF};
  EXPECT_FALSE(nearest_obstacle(ring(r), 1.5).detected);
  const std::vector<float> nan_only{kNaNF, kNaNF};
  EXPECT_FALSE(nearest_obstacle(ring(nan_only), 1.5).detected);
}

// Angles are wrapped into (-pi, pi]: a ring starting at -pi reports its
// first beam at +pi; beam 3 of 4 (inc 90 deg) at -pi + 270 deg = +90 deg.
TEST(NavScan, AnglesWrapped) {
  const std::vector<float> back{0.5f, kInfF, kInfF, kInfF};
  EXPECT_DOUBLE_EQ(nearest_obstacle(ring(back, -kPi), 1.5).angle_rad, kPi);
  const std::vector<float> left{kInfF, kInfF, kInfF, 0.5f};
  EXPECT_NEAR(nearest_obstacle(ring(left, -kPi), 1.5).angle_rad, kPi / 2, 1e-12);
}

// A beam's direction, unwrapped: 8 beams from -pi, 45 deg apart, beam 5 at
// -pi + 225 deg = +45 deg in the robot's frame; with the robot heading 90
// deg, +135 deg in the world's. Heading first, so (h + min) + i inc to the bit.
TEST(NavScan, BeamAngleInTheRobotsAndTheWorldsFrame) {
  const std::vector<float> r(8, kInfF);
  const ScanView s = ring(r, -kPi);
  EXPECT_NEAR(s.beam_angle_rad(5), kPi / 4, 1e-12);
  EXPECT_NEAR(s.beam_angle_rad(5, kPi / 2), 3 * kPi / 4, 1e-12);
  EXPECT_EQ(s.beam_angle_rad(0), -kPi);
  const double h = 0.1;
  EXPECT_EQ(s.beam_angle_rad(3, h), h + s.angle_min_rad + 3.0 * s.angle_increment_rad);
}

// A contact the sensor cannot resolve (below range_min) counts as range_min.
TEST(NavScan, BelowMinimumCountsAsMinimum) {
  const std::vector<float> r{0.0f, 1.0f};
  const auto n = nearest_obstacle(ring(r), 1.5);
  ASSERT_TRUE(n.detected);
  EXPECT_DOUBLE_EQ(n.distance_m, 0.02);
}

TEST(NavScan, ProblemsDetected) {
  const std::vector<float> none;
  EXPECT_EQ(check_scan(ring(none)), ScanProblem::kEmpty);
  const std::vector<float> two{1.0f, 1.0f};
  ScanView s = ring(two);
  EXPECT_EQ(check_scan(s), ScanProblem::kNone);
  s.angle_increment_rad = 0.0;
  EXPECT_EQ(check_scan(s), ScanProblem::kBadGeometry);
  s = ring(two);
  s.angle_min_rad = std::nan("");
  EXPECT_EQ(check_scan(s), ScanProblem::kBadGeometry);
}

// Sector of +-50 deg around +90 deg in an 8-beam ring holds beams 2 only
// (45 and 135 deg are 45 deg away: inside too) -> beams 1, 2, 3.
TEST(NavScan, MinRangeInSector) {
  const std::vector<float> r{0.1f, 1.0f, 2.0f, 3.0f, 0.2f, 0.2f, 0.2f, 0.2f};
  EXPECT_DOUBLE_EQ(min_range_in_sector(ring(r), kPi / 2, 50 * kPi / 180), 1.0);
  EXPECT_DOUBLE_EQ(min_range_in_sector(ring(r), kPi / 2, 10 * kPi / 180), 2.0);
}

// The front sector (velocity controller) of 180 deg holds beams with
// |angle| <= 90 deg: in an 8-beam ring beams 0, 1, 2, 6, 7.
TEST(NavScan, ReducerSplitsFrontSector) {
  ScanReducer reducer(1.5, kPi);
  const std::vector<float> behind{kInfF, kInfF, kInfF, kInfF, 0.5f, kInfF, kInfF, kInfF};
  auto res = reducer.reduce(ring(behind));
  EXPECT_TRUE(res.all.detected);
  EXPECT_FALSE(res.front.detected);
  const std::vector<float> both{kInfF, kInfF, 1.0f, kInfF, 0.5f, kInfF, kInfF, kInfF};
  res = reducer.reduce(ring(both));
  EXPECT_DOUBLE_EQ(res.all.distance_m, 0.5);
  EXPECT_DOUBLE_EQ(res.front.distance_m, 1.0);
  EXPECT_DOUBLE_EQ(res.front.angle_rad, kPi / 2);
}

// ----------------------------------------------------------- conventions

// Robot at the origin heading along +x, goal at (1, 1): beta = 45 deg, so
// theta = alpha - beta = -45 deg (the goal is to the left).
TEST(NavConventions, GoalAngleIsAlphaMinusBeta) {
  EXPECT_DOUBLE_EQ(goal_angle(0.0, std::atan2(1.0, 1.0)), -kPi / 4);
  EXPECT_DOUBLE_EQ(goal_bearing_in_robot_frame(goal_angle(0.0, kPi / 4)), kPi / 4);
  // Across the cut: alpha = pi - 0.1, beta = -pi + 0.1 -> 2 pi - 0.2 -> -0.2.
  EXPECT_NEAR(goal_angle(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
  EXPECT_DOUBLE_EQ(geometry::wrap_angle(-kPi), kPi);
}

// ------------------------------------------------------------ bindings

// Inputs are declared (gamma, d, theta) with coefficients (0.5, 2, -1):
// d = 1, theta = 10 deg, gamma = -20 deg -> 0.5*(-20) + 2*1 - 10 = -18 deg.
TEST(NavBindings, SteeringInputsByNameInDegrees) {
  SteeringController s(fuzzy::Controller(testing::steering_linear(2.0, -1.0, 0.5)),
                       testing::steering_binding());
  EXPECT_NEAR(s.delta_heading(1.0, geometry::deg2rad(10), geometry::deg2rad(-20)), geometry::deg2rad(-18),
              1e-12);
  EXPECT_DOUBLE_EQ(s.distance_far_m(), 4.0);
}

// In radians the same coefficients give -0.1 + 2 - 0.1 = 1.8 rad.
TEST(NavBindings, SteeringInRadians) {
  auto b = testing::steering_binding();
  b.angle_unit = AngleUnit::kRadians;
  SteeringController s(fuzzy::Controller(testing::steering_linear(2.0, -1.0, 0.5)), b);
  EXPECT_NEAR(s.delta_heading(1.0, 0.1, -0.2), 1.8, 1e-12);
}

// Eq. (11) through the binding: d in {near: left shoulder 0.5..1.5, far:
// right shoulder 0.5..1.5}; near -> +30 deg, far -> 0. At d = 1: mu = 0.5
// each, (0.5*30 + 0.5*0) / 1 = 15 deg.
TEST(NavBindings, WeightedAverageThroughBinding) {
  fuzzy::Model m = testing::steering_linear(0, 0, 0);
  m.inputs[1].terms = {{"near", fuzzy::LeftShoulder{0.5, 1.5}, {}},
                       {"far", fuzzy::RightShoulder{0.5, 1.5}, {}}};
  m.outputs[0].terms = {{"left", fuzzy::Constant{30}, {}}, {"null", fuzzy::Constant{0}, {}}};
  m.rules = {{{{1, 0}}, {{0, 0}}, 1.0}, {{{1, 1}}, {{0, 1}}, 1.0}};
  SteeringController s(fuzzy::Controller(m), testing::steering_binding());
  EXPECT_NEAR(s.delta_heading(1.0, 0.0, 0.0), geometry::deg2rad(15), 1e-12);
  EXPECT_NEAR(s.delta_heading(0.25, 0.0, 0.0), geometry::deg2rad(30), 1e-12);
}

TEST(NavBindings, MissingInputNamed) {
  auto b = testing::steering_binding();
  b.goal_angle_input = "theta";
  try {
    SteeringController s(fuzzy::Controller(testing::steering_linear(0, 0, 0)), b);
    FAIL() << "accepted a missing input";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "steering.inputs.goal_angle");
    EXPECT_NE(std::string(e.what()).find("no input 'theta'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("obstacle_angle, distance, goal_angle"), std::string::npos);
  }
}

TEST(NavBindings, WrongInputCount) {
  EXPECT_THROW(
      SteeringController(fuzzy::Controller(testing::velocity_linear(0, 0, 0)), testing::steering_binding()),
      ParamError);
}

// delta_v = 0.1 d + 0.01 d_g + 0.02 at d = 1, d_g = 5: 0.17; scaled by 0.5:
// 0.085 per step; read as an acceleration over a 0.05 s step: 0.00425.
TEST(NavBindings, VelocityScaled) {
  auto b = testing::velocity_binding();
  b.output_scale = 0.5;
  VelocityController v(fuzzy::Controller(testing::velocity_linear(0.1, 0.01, 0.02)), b);
  EXPECT_NEAR(v.delta_speed(1.0, 5.0, 0.05), 0.085, 1e-12);
  b.output_unit = SpeedChangeUnit::kPerSecond;
  VelocityController a(fuzzy::Controller(testing::velocity_linear(0.1, 0.01, 0.02)), b);
  EXPECT_NEAR(a.delta_speed(1.0, 5.0, 0.05), 0.00425, 1e-12);
}

// Free run, footprint ring 0.35 m grown to 0.45 m, 16 beams.
TEST(NavScan, FreeRunOfTheGrownFootprint) {
  const FreeRunGeometry g{0.35, 0.45, 0.9};
  std::vector<float> r(16, kInfF);
  r[0] = 1.0f;  // return at (1.35, 0) from the centre
  EXPECT_NEAR(free_run(ring(r), g, 0.0, 3.0), 0.9, 1e-6);
  EXPECT_DOUBLE_EQ(free_run(ring(r), g, kPi / 2, 3.0), 3.0);  // beside: lateral 1.35
  EXPECT_DOUBLE_EQ(free_run(ring(r), g, kPi, 3.0), 3.0);      // behind: moving away
  EXPECT_DOUBLE_EQ(free_run(ring(r), g, 0.0, 0.5), 0.5);      // capped
  r[1] = 1.0f;                                                // and at 22.5 deg: 0.527 m apart, joined
  // Between them (11.25 deg): the chord lies 1.35 cos 11.25 = 1.3241 m
  // ahead: 0.8741; the two points alone: 1.3241 - sqrt(0.45^2 - 0.2634^2).
  EXPECT_NEAR(free_run(ring(r), g, geometry::deg2rad(11.25), 3.0), 1.3241 - 0.45, 1e-3);
  EXPECT_NEAR(free_run(ring(r), {0.35, 0.45, 0.1}, geometry::deg2rad(11.25), 3.0),
              1.3241 - std::sqrt(0.45 * 0.45 - 0.2634 * 0.2634), 1e-3);
  std::vector<float> touching(16, kInfF);
  touching[0] = 0.05f;  // 0.40 m from the centre, inside the grown disc
  EXPECT_DOUBLE_EQ(free_run(ring(touching), g, 0.0, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(free_run(ring(touching), g, kPi, 3.0), 3.0);
}

// ------------------------------------------------------------ navigator

StepInput at(double x, double y, double heading, double speed, const ScanView& scan, double t = 0.0) {
  StepInput in;
  in.time_s = t;
  in.x_m = x;
  in.y_m = y;
  in.heading_rad = heading;
  in.speed_mps = speed;
  in.scan = scan;
  return in;
}

const std::vector<float> kClear(16, kInfF);

Goal goal_at(double x, double y, std::uint32_t id = 1) {
  Goal g;
  g.id = id;
  g.x_m = x;
  g.y_m = y;
  g.tolerance_m = 0.2;
  g.max_speed_mps = 0.5;
  return g;
}

TEST(Navigator, IdleWithoutGoalBrakes) {
  Navigator nav(test_params(), seek_controllers());
  const auto out = nav.step(at(0, 0, 0, 0.3, ring(kClear)));
  EXPECT_EQ(out.state, NavState::kIdle);
  EXPECT_EQ(out.delta_heading_rad, 0.0);
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, -0.1);  // max_delta_speed_mps
  EXPECT_TRUE(std::isinf(out.nearest_obstacle_m));
}

// Goal at (10, 1) from the origin heading +x: theta = -atan(0.1); the test
// steering says delta_theta = -theta = +0.0997 rad (CCW, towards the goal).
TEST(Navigator, TurnsTowardsTheGoalCounterClockwise) {
  Navigator nav(test_params(), seek_controllers());
  nav.set_goal(goal_at(10, 1));
  const auto out = nav.step(at(0, 0, 0, 0.0, ring(kClear)));
  EXPECT_EQ(out.state, NavState::kMoving);
  EXPECT_NEAR(out.theta_rad, -std::atan(0.1), 1e-12);
  EXPECT_NEAR(out.delta_heading_rad, std::atan(0.1), 1e-12);
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, 0.05);
  EXPECT_DOUBLE_EQ(out.distance_to_goal_m, std::hypot(10.0, 1.0));
  EXPECT_EQ(out.goal_id, 1u);
}

// Goal straight to the right (0, -2): theta = +90 deg -> -90 deg, clamped
// to -max_delta_heading (0.5 rad).
TEST(Navigator, HeadingChangeClamped) {
  Navigator nav(test_params(), seek_controllers());
  nav.set_goal(goal_at(0, -2));
  EXPECT_DOUBLE_EQ(nav.step(at(0, 0, 0, 0.0, ring(kClear))).delta_heading_rad, -0.5);
}

// At 0.48 m/s under a 0.5 m/s limit, +0.05 becomes +0.02.
TEST(Navigator, SpeedCappedAtGoalLimit) {
  Navigator nav(test_params(), seek_controllers());
  nav.set_goal(goal_at(10, 0));
  EXPECT_NEAR(nav.step(at(0, 0, 0, 0.48, ring(kClear))).delta_speed_mps, 0.02, 1e-12);
}

// Never below zero speed: -0.05 at 0.03 m/s becomes -0.03.
TEST(Navigator, SpeedNotNegative) {
  Navigator nav(test_params(), seek_controllers(-0.05));
  nav.set_goal(goal_at(10, 0));
  EXPECT_NEAR(nav.step(at(0, 0, 0, 0.03, ring(kClear))).delta_speed_mps, -0.03, 1e-12);
}

TEST(Navigator, ArrivesBrakesAndLatches) {
  Navigator nav(test_params(), seek_controllers());
  nav.set_goal(goal_at(1, 0));
  EXPECT_EQ(nav.step(at(0, 0, 0, 0.2, ring(kClear))).state, NavState::kMoving);
  auto out = nav.step(at(0.85, 0, 0, 0.2, ring(kClear)));  // 0.15 <= 0.2
  EXPECT_EQ(out.state, NavState::kArrived);
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, -0.1);
  EXPECT_EQ(out.delta_heading_rad, 0.0);
  out = nav.step(at(1.25, 0, 0, 0.05, ring(kClear)));  // coasted past: still arrived
  EXPECT_EQ(out.state, NavState::kArrived);
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, -0.05);
  nav.set_goal(goal_at(5, 0, 2));  // a new goal restarts
  EXPECT_EQ(nav.step(at(1.25, 0, 0, 0.0, ring(kClear))).state, NavState::kMoving);
}

TEST(Navigator, ViaPointKeepsGoing) {
  Navigator nav(test_params(), seek_controllers());
  Goal g = goal_at(1, 0);
  g.stop_at_goal = false;
  nav.set_goal(g);
  const auto out = nav.step(at(0.9, 0, 0, 0.2, ring(kClear)));
  EXPECT_EQ(out.state, NavState::kArrived);
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, 0.05);
}

TEST(Navigator, GoalToleranceDefaultsToParams) {
  NavigatorParams p = test_params();
  p.arrival_tolerance_m = 0.5;
  Navigator nav(p, seek_controllers());
  Goal g = goal_at(1, 0);
  g.tolerance_m = 0.0;
  nav.set_goal(g);
  EXPECT_EQ(nav.step(at(0.6, 0, 0, 0.2, ring(kClear))).state, NavState::kArrived);
}

// Steering only: constant cruise 0.3 m/s; from 0.1 m/s the +0.2 is clamped
// to max_delta_speed (0.1); the velocity controller is not consulted.
TEST(Navigator, ConstantSpeedMode) {
  NavigatorParams p = test_params();
  p.speed_mode = SpeedMode::kConstant;
  Navigator nav(p, seek_controllers(-0.05));
  nav.set_goal(goal_at(10, 0));
  EXPECT_DOUBLE_EQ(nav.step(at(0, 0, 0, 0.1, ring(kClear))).delta_speed_mps, 0.1);
  EXPECT_NEAR(nav.step(at(0, 0, 0, 0.25, ring(kClear))).delta_speed_mps, 0.05, 1e-12);
}

// "none -> far": with steering = d + gamma (deg), an empty cylinder feeds
// d = 4 (the distance universe's top) and gamma = 90 -> 94 deg.
TEST(Navigator, NoObstacleIsFarLeft) {
  NavigatorParams p = test_params();
  p.max_delta_heading_rad = kPi;
  ControllerSet c = seek_controllers();
  c.steering =
      SteeringController(fuzzy::Controller(testing::steering_linear(1, 0, 1)), testing::steering_binding());
  Navigator nav(p, c);
  nav.set_goal(goal_at(10, 0));
  EXPECT_NEAR(nav.step(at(0, 0, 0, 0, ring(kClear))).delta_heading_rad, geometry::deg2rad(94), 1e-12);
  // An obstacle at 1 m, beam 4 of 16 (+90 deg): 1 + 90 = 91 deg.
  std::vector<float> r = kClear;
  r[4] = 1.0f;
  const auto out = nav.step(at(0, 0, 0, 0, ring(r)));
  EXPECT_NEAR(out.delta_heading_rad, geometry::deg2rad(91), 1e-12);
  EXPECT_DOUBLE_EQ(out.nearest_obstacle_m, 1.0);
  EXPECT_DOUBLE_EQ(out.obstacle_angle_rad, kPi / 2);
}

// The velocity controller's d comes from the front sector: delta_v = d.
TEST(Navigator, VelocitySeesTheFrontSector) {
  NavigatorParams p = test_params();
  p.max_delta_speed_mps = 10;
  ControllerSet c = seek_controllers();
  c.velocity =
      VelocityController(fuzzy::Controller(testing::velocity_linear(1, 0, 0)), testing::velocity_binding());
  Navigator nav(p, c);
  Goal g = goal_at(10, 0);
  g.max_speed_mps = 10;
  nav.set_goal(g);
  std::vector<float> r = kClear;
  r[8] = 0.5f;  // straight behind
  auto out = nav.step(at(0, 0, 0, 0, ring(r)));
  EXPECT_DOUBLE_EQ(out.nearest_obstacle_m, 0.5);  // steering sees it
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, 4.0);     // velocity does not: far = 4
  r[2] = 0.75f;                                   // 45 deg to the left
  EXPECT_DOUBLE_EQ(nav.step(at(0, 0, 0, 0, ring(r))).delta_speed_mps, 0.75);
}

// Creep: the rules say slow down (-0.05) at a halt with a clear front:
// +0.05 instead; with an obstacle 0.2 m ahead (< 0.3 m) it stays halted.
TEST(Navigator, CreepsWhenHaltedAndClear) {
  NavigatorParams p = test_params();
  p.creep_speed_mps = 0.05;
  Navigator nav(p, seek_controllers(-0.05));
  nav.set_goal(goal_at(10, 0));
  EXPECT_DOUBLE_EQ(nav.step(at(0, 0, 0, 0, ring(kClear))).delta_speed_mps, 0.05);
  std::vector<float> r = kClear;
  r[0] = 0.2f;
  EXPECT_DOUBLE_EQ(nav.step(at(0, 0, 0, 0, ring(r))).delta_speed_mps, 0.0);
}

TEST(Navigator, BadInputsStop) {
  Navigator nav(test_params(), seek_controllers());
  nav.set_goal(goal_at(10, 0));
  const std::vector<float> none;
  auto out = nav.step(at(0, 0, 0, 0.3, ring(none)));
  EXPECT_EQ(out.state, NavState::kStopped);
  EXPECT_DOUBLE_EQ(out.delta_speed_mps, -0.3);
  out = nav.step(at(std::nan(""), 0, 0, 0.3, ring(kClear)));
  EXPECT_EQ(out.state, NavState::kStopped);
  EXPECT_EQ(out.delta_speed_mps, 0.0);  // speed unknown: no change
  EXPECT_EQ(nav.stop(0.04).delta_speed_mps, -0.04);
}

// ------------------------------------------------------- stuck and escape

TEST(NavProgress, WindowRestartsOnProgress) {
  ProgressMonitor m(StuckParams{10.0, 0.5});
  m.reset(0.0, 5.0);
  EXPECT_FALSE(m.update(9.9, 4.6));   // 0.4 m: not enough
  EXPECT_TRUE(m.update(10.0, 4.6));   // window over
  EXPECT_FALSE(m.update(10.1, 4.5));  // 0.5 m: progress, window restarts at 10.1
  EXPECT_FALSE(m.update(20.0, 4.5));
  EXPECT_TRUE(m.update(20.1, 4.5));
  EXPECT_DOUBLE_EQ(m.anchor_distance_m(), 4.5);
}

TEST(Navigator, ReportsStuckWithoutEscape) {
  NavigatorParams p = test_params();
  p.stuck = {5.0, 0.25};
  Navigator nav(p, seek_controllers());
  nav.set_goal(goal_at(10, 0));
  EXPECT_EQ(nav.step(at(0, 0, 0, 0, ring(kClear), 0.0)).state, NavState::kMoving);
  EXPECT_EQ(nav.step(at(0.1, 0, 0, 0, ring(kClear), 4.9)).state, NavState::kMoving);
  EXPECT_EQ(nav.step(at(0.2, 0, 0, 0, ring(kClear), 5.0)).state, NavState::kStuck);
  EXPECT_EQ(nav.active_behavior(), "fuzzy");
  EXPECT_EQ(nav.step(at(0.3, 0, 0, 0, ring(kClear), 6.0)).state, NavState::kMoving);  // 0.3 m progress
}

NavigatorParams escape_params() {
  NavigatorParams p = test_params();
  p.stuck = {5.0, 0.25};
  p.escape.enabled = true;
  p.escape.max_duration_s = 30.0;
  return p;
}

TEST(Navigator, EscapesWhenStuckAndReturns) {
  Navigator nav(escape_params(), seek_controllers());
  nav.set_goal(goal_at(10, 0));
  nav.step(at(5, 0, 0, 0, ring(kClear), 0.0));
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 5.0)).state, NavState::kEscaping);
  EXPECT_EQ(nav.active_behavior(), "wall_follow");
  // Not closer than the hit point (5 m) by the 0.3 m margin: still escaping.
  EXPECT_EQ(nav.step(at(5.2, 0, 0, 0, ring(kClear), 6.0)).state, NavState::kEscaping);
  // 4.5 m from the goal and its direction free: back to seeking.
  EXPECT_EQ(nav.step(at(5.5, 0, 0, 0, ring(kClear), 7.0)).state, NavState::kMoving);
  EXPECT_EQ(nav.active_behavior(), "fuzzy");
}

TEST(Navigator, EscapeWaitsForAFreeGoalDirection) {
  Navigator nav(escape_params(), seek_controllers());
  nav.set_goal(goal_at(10, 0));
  nav.step(at(5, 0, 0, 0, ring(kClear), 0.0));
  ASSERT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 5.0)).state, NavState::kEscaping);
  std::vector<float> wall_ahead = kClear;
  wall_ahead[0] = 0.6f;  // the goal is straight ahead, behind a wall
  EXPECT_EQ(nav.step(at(5.5, 0, 0, 0, ring(wall_ahead), 7.0)).state, NavState::kEscaping);
}

TEST(Navigator, EscapeGivesUpAndReportsStuck) {
  Navigator nav(escape_params(), seek_controllers());
  nav.set_goal(goal_at(10, 0));
  nav.step(at(5, 0, 0, 0, ring(kClear), 0.0));
  ASSERT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 5.0)).state, NavState::kEscaping);
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 34.9)).state, NavState::kEscaping);
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 35.0)).state, NavState::kStuck);
  // A new window must pass before the next attempt.
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 39.9)).state, NavState::kMoving);
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 40.0)).state, NavState::kEscaping);
}

TEST(NavProgress, HaltedShortOfTheGoalIsStuckAtOnce) {
  NavigatorParams p = test_params();
  p.stuck = {5.0, 0.25, 2.0, 0.02};
  Navigator nav(p, seek_controllers());
  nav.set_goal(goal_at(10, 0));
  EXPECT_EQ(nav.step(at(0, 0, 0, 0.0, ring(kClear), 0.0)).state, NavState::kMoving);
  EXPECT_EQ(nav.step(at(0, 0, 0, 0.01, ring(kClear), 1.9)).state, NavState::kMoving);
  EXPECT_EQ(nav.step(at(0, 0, 0, 0.0, ring(kClear), 2.0)).state, NavState::kStuck);
  EXPECT_EQ(nav.step(at(0, 0, 0, 0.1, ring(kClear), 2.1)).state, NavState::kMoving);  // moving again
  EXPECT_EQ(nav.step(at(0, 0, 0, 0.0, ring(kClear), 4.0)).state, NavState::kMoving);  // halted 1.9 s
}

// Wall following, footprint 0.35 m, passable = grown by 0.1 m (0.45),
// comfortable = grown by 0.3 m (0.65), look-ahead 0.5 m, 10 deg sweep.
TEST(NavWallFollow, HandComputedMotion) {
  NavigatorParams p = escape_params();
  p.escape.side = +1;  // boundary on the left
  p.escape.speed_mps = 0.25;
  p.escape.pass_clearance_m = 0.1;
  p.escape.wall_distance_m = 0.3;
  p.escape.look_ahead_m = 0.5;
  const ControllerSet c = seek_controllers();
  WallFollow w(BehaviorContext{p, c});
  Perception per;
  per.max_speed_mps = 0.5;
  // A post abeam left, 0.4 m clear: its return at (0, 0.75) from the centre.
  // Swept clockwise from 90 deg: passable first at 50 deg (lateral 0.482 >=
  // 0.45; at 60 deg it touches after 0.40 m), comfortable at 20 deg
  // (lateral 0.705 >= 0.65; at 30 deg it touches after 0.35 m). 30 deg
  // apart: the comfortable one, at 0.25 cos 20 deg.
  std::vector<float> r = kClear;
  r[4] = 0.4f;
  ScanView s = ring(r);
  per.scan = &s;
  w.activate(per);
  EXPECT_EQ(w.side(), 1);
  Motion m = w.compute(per);
  EXPECT_NEAR(m.delta_heading_rad, geometry::deg2rad(20), 1e-9);
  EXPECT_NEAR(m.delta_speed_mps, 0.25 * std::cos(geometry::deg2rad(20)), 1e-9);
  // A wall dead ahead, 0.25 m clear, return at (0.6, 0): passable first at
  // -50 deg (lateral 0.46), comfortable only once it is behind, at -100
  // deg: turn right in place (speed 0), and keep turning right.
  r = kClear;
  r[0] = 0.25f;
  s = ring(r);
  m = w.compute(per);
  EXPECT_NEAR(m.delta_heading_rad, geometry::deg2rad(-100), 1e-9);
  EXPECT_DOUBLE_EQ(m.delta_speed_mps, 0.0);
  w.gave_up();
  w.activate(per);
  EXPECT_EQ(w.side(), -1);
}

// Stuck again within hit_memory_m of where an escape for the same goal
// began: the other side than that one; elsewhere, or for another goal, the
// free-space choice (-1 for this scan, as in SideTowardsFreeSpace).
TEST(NavWallFollow, OtherSideWhereAnEscapeBegan) {
  NavigatorParams p = escape_params();
  p.escape.pass_clearance_m = 0.1;
  p.escape.look_ahead_m = 0.5;
  p.escape.hit_memory_m = 1.0;
  const ControllerSet c = seek_controllers();
  WallFollow w(BehaviorContext{p, c});
  std::vector<float> r = kClear;
  r[0] = 0.5f;
  r[15] = 0.5f;
  const ScanView s = ring(r);
  Perception per;
  per.scan = &s;
  per.goal_x_m = 10.0;
  per.goal_distance_m = 10.0;
  w.activate(per);
  EXPECT_EQ(w.side(), -1);
  per.x_m = 0.9;
  w.activate(per);
  EXPECT_EQ(w.side(), 1);  // 0.9 m from the first
  per.x_m = 1.8;           // 0.9 m from the second (+1): -1
  w.activate(per);
  EXPECT_EQ(w.side(), -1);
  per.x_m = 5.0;
  w.activate(per);
  EXPECT_EQ(w.side(), -1);  // nowhere near: free space
  per.x_m = 5.0;
  per.goal_x_m = -10.0;  // another goal: free space again
  w.activate(per);
  EXPECT_EQ(w.side(), -1);
}

// Stall: not 0.5 m from where it was 10 s ago -> failed (the navigator
// gives up on the escape); getting that far restarts the watch.
TEST(NavWallFollow, StallFails) {
  NavigatorParams p = escape_params();
  p.escape.stall_s = 10.0;
  p.escape.stall_distance_m = 0.5;
  const ControllerSet c = seek_controllers();
  WallFollow w(BehaviorContext{p, c});
  const ScanView s = ring(kClear);
  Perception per;
  per.scan = &s;
  per.max_speed_mps = 0.5;
  w.activate(per);
  per.time_s = 5.0;
  per.x_m = 0.3;
  w.compute(per);
  EXPECT_FALSE(w.failed(per));
  per.time_s = 10.0;
  per.x_m = 0.45;
  w.compute(per);
  EXPECT_TRUE(w.failed(per));
  per.x_m = 0.5;  // 0.5 m from the start: watch restarts at 10 s
  w.compute(per);
  EXPECT_FALSE(w.failed(per));
  per.time_s = 19.9;
  EXPECT_FALSE(w.failed(per));
  per.time_s = 20.0;
  EXPECT_TRUE(w.failed(per));
}

TEST(Navigator, EscapeStalledGivesUp) {
  NavigatorParams p = escape_params();
  p.escape.stall_s = 10.0;
  Navigator nav(p, seek_controllers());
  nav.set_goal(goal_at(10, 0));
  nav.step(at(5, 0, 0, 0, ring(kClear), 0.0));
  ASSERT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 5.0)).state, NavState::kEscaping);
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 14.9)).state, NavState::kEscaping);
  EXPECT_EQ(nav.step(at(5, 0, 0, 0, ring(kClear), 15.0)).state, NavState::kStuck);  // not 30 s
}

// Side by free space: goal straight ahead behind an obstacle ahead and
// ahead-right (returns at 0 and -22.5 deg, 0.5 m clear, joined): the first
// direction free for 0.5 m nearest the goal's bearing is +30 deg (at +20 it
// touches after 0.455 m): pass left of it, the obstacle on the right.
TEST(NavWallFollow, SideTowardsFreeSpace) {
  NavigatorParams p = escape_params();
  p.escape.pass_clearance_m = 0.1;
  p.escape.look_ahead_m = 0.5;
  const ControllerSet c = seek_controllers();
  WallFollow w(BehaviorContext{p, c});
  Perception per;
  per.theta_rad = 0.0;
  per.goal_distance_m = 5.0;
  std::vector<float> r = kClear;
  r[0] = 0.5f;
  r[15] = 0.5f;
  ScanView s = ring(r);
  per.scan = &s;
  EXPECT_EQ(w.side_towards_free_space(per), -1);
  w.activate(per);
  EXPECT_EQ(w.side(), -1);
  r = kClear;
  r[0] = 0.5f;
  r[1] = 0.5f;
  s = ring(r);
  EXPECT_EQ(w.side_towards_free_space(per), 1);
}

// --------------------------------------------------------------- registry

class Spin final : public Behavior {
 public:
  explicit Spin(const BehaviorContext&) {}
  std::string_view type() const noexcept override { return "spin"; }
  Motion compute(const Perception&) noexcept override { return {0.25, 0.0}; }
};

TEST(NavRegistry, CustomSeekBehaviour) {
  BehaviorRegistry r = default_registry();
  r.add_type<Spin>("spin");
  EXPECT_THROW(r.add_type<Spin>("spin"), std::invalid_argument);
  NavigatorParams p = test_params();
  p.seek_behavior = "spin";
  Navigator nav(p, seek_controllers(), r);
  nav.set_goal(goal_at(10, 0));
  EXPECT_DOUBLE_EQ(nav.step(at(0, 0, 0, 0, ring(kClear))).delta_heading_rad, 0.25);
}

TEST(NavRegistry, UnknownBehaviourNamed) {
  NavigatorParams p = test_params();
  p.escape.enabled = true;
  p.escape.behavior = "teleport";
  try {
    Navigator nav(p, seek_controllers());
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_EQ(e.field(), "behaviors.escape");
    EXPECT_NE(std::string(e.what()).find("fuzzy, plan, wall_follow"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fzm::navigator

namespace fzm::navigator {
namespace {

// Turn commitment: steering = k_theta * theta (deg) with k = -1, i.e. the
// controller flips with the sign of theta. With an obstacle 0.8 m dead
// ahead the first decision (theta = -10 deg -> +10 deg, CCW) holds when
// theta becomes +10 deg (controller: -10 deg): +10 deg. Once the way ahead
// is clear the controller rules again.
TEST(NavCommit, KeepsTheFirstTurnWhileBlocked) {
  NavigatorParams p = test_params();
  Navigator nav(p, seek_controllers());
  nav.set_goal(goal_at(10, 0));
  std::vector<float> blocked(16, kInfF);
  blocked[0] = 0.8f;
  const double th = geometry::deg2rad(10);
  // Heading +-10 deg relative to the goal line along +x: theta = alpha.
  EXPECT_NEAR(nav.step(at(0, 0, -th, 0, ring(blocked))).delta_heading_rad, th, 1e-12);
  EXPECT_NEAR(nav.step(at(0, 0, th, 0, ring(blocked))).delta_heading_rad, th, 1e-12);
  EXPECT_NEAR(nav.step(at(0, 0, th, 0, ring(kClear))).delta_heading_rad, -th, 1e-12);
  p.commit.enabled = false;
  Navigator plain(p, seek_controllers());
  plain.set_goal(goal_at(10, 0));
  plain.step(at(0, 0, -th, 0, ring(blocked)));
  EXPECT_NEAR(plain.step(at(0, 0, th, 0, ring(blocked))).delta_heading_rad, -th, 1e-12);
}

}  // namespace
}  // namespace fzm::navigator
