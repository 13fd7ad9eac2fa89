// The tracker wired into Navigator::step (tracking.*, docs/navigator.md
// "Tracking moving obstacles"), without DDS: the shipped parameters with
// tracking on and off, a simulated 16-beam ring (exact ray casts on
// circles) and a closed loop with a unicycle that keeps its speed in
// [0, 0.6] m/s and changes it by at most 0.1 m/s a step, as the rooms'
// robots do.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

#include "fzm/navigator/navigator.hpp"
#include "moving_world.hpp"

namespace fzm::navigator {
namespace {

using Eigen::Vector2d;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.05;
constexpr double kRobotRadius = 0.35;

using namespace moving_world;

// 16 beams from -pi, CCW, clearances from the ring, +inf beyond 5 m.
void ring_scan(const std::vector<Circle>& world, double t, const Vector2d& robot, double heading,
               std::vector<float>& ranges, ScanView& view) {
  Scan s = scan(World{world, {}}, t, robot, heading, Ring{16, kRobotRadius, 5.0});
  ranges = std::move(s.ranges);
  view = {-kPi, 2 * kPi / 16, 0.02, 5.0, ranges};
}

NavigatorParams params(bool tracking, bool approach_cue = false) {
  NavigatorParams p = load_params(FZM_SOURCE_DIR "/config/navigator_tracking.yaml");
  p.tracking.enabled = tracking;
  p.tracking.approach_cue = approach_cue;
  return p;
}

struct StepLog {
  StepOutput out;
  Vector2d position;
  double speed;
};

struct RunLog {
  std::vector<StepLog> steps;
  double min_gap_m = kInf;  // smallest distance between the robot's and a mover's surfaces
  bool yielded = false;
};

// Closed loop: the navigator drives the unicycle towards `goal` among
// `world` for `steps` steps (or until it arrives, when stop_on_arrival).
RunLog drive(const NavigatorParams& p, const std::vector<Circle>& world, Vector2d start, double heading,
             Vector2d goal, int steps, bool stop_on_arrival = true) {
  const ControllerSet c = load_controllers(p);
  Navigator nav(p, c);
  Goal g;
  g.id = 1;
  g.x_m = goal.x();
  g.y_m = goal.y();
  g.max_speed_mps = 0.5;
  nav.set_goal(g);
  RunLog log;
  Vector2d x = start;
  double speed = 0.0;
  std::vector<float> ranges;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    StepInput in;
    in.step = static_cast<std::uint64_t>(k);
    in.time_s = t;
    in.dt_s = kDt;
    in.x_m = x.x();
    in.y_m = x.y();
    in.heading_rad = heading;
    in.speed_mps = speed;
    ring_scan(world, t, x, heading, ranges, in.scan);
    const StepOutput out = nav.step(in);
    log.steps.push_back({out, x, speed});
    log.yielded = log.yielded || out.yielding;
    if (std::getenv("FZM_TRACKING_TRACE") != nullptr) {  // one line per step, to look at a failure
      const Threat& th = nav.last_threat();
      std::printf("t %.2f x %.2f %.2f h %.2f v %.2f yield %d threat %d ttc %.2f d %.2f dv %.3f dh %.3f\n", t,
                  x.x(), x.y(), heading, speed, out.yielding, th.found, th.time_to_collision_s, th.distance_m,
                  out.delta_speed_mps, out.delta_heading_rad);
    }
    for (const Circle& m : world) {
      if (m.velocity.norm() > 0)
        log.min_gap_m = std::min(log.min_gap_m, (m.at(t) - x).norm() - m.radius - kRobotRadius);
    }
    speed = std::clamp(speed + std::clamp(out.delta_speed_mps, -0.1, 0.1), 0.0, 0.6);
    heading += out.delta_heading_rad;
    x += kDt * speed * Vector2d(std::cos(heading), std::sin(heading));
    if (stop_on_arrival && out.state == NavState::kArrived) break;
  }
  return log;
}

const std::vector<Circle> kPillars{
    {{2.0, 0.9}, 0.3}, {{3.5, -0.8}, 0.25}, {{5.0, 0.6}, 0.4}, {{1.5, -1.6}, 0.2}};

TEST(NavTracking, ShippedFileHasTrackingOffAndTheTrackingFileOn) {
  const NavigatorParams shipped = load_params(FZM_SOURCE_DIR "/config/navigator.yaml");
  EXPECT_FALSE(shipped.tracking.enabled);
  EXPECT_FALSE(shipped.guard.enabled);
  const NavigatorParams c = params(true);
  EXPECT_TRUE(c.tracking.enabled);
  EXPECT_TRUE(c.guard.enabled);
  // Everything else as the shipped file: only tracking.* and guard.* differ.
  const auto a = param_values(shipped), b = param_values(c);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].key.rfind("tracking.", 0) == 0 || a[i].key.rfind("guard.", 0) == 0) continue;
    EXPECT_EQ(a[i].fallback, b[i].fallback) << a[i].key;
  }
  const ControllerSet cs = load_controllers(shipped);
  EXPECT_EQ(Navigator(shipped, cs).tracker(), nullptr);
  EXPECT_NE(Navigator(c, cs).tracker(), nullptr);
}

// Nothing moves: the same commands with tracking on as off, step for step
// (no pillar is taken for a mover, so nothing of the wiring acts). The
// approach cue is off here: it acts on bodies not yet classified, and a
// pillar's returns seen by a sparse ring may slide toward the robot (see
// the next test).
TEST(NavTracking, StaticWorldSameCommandsAsOff) {
  const RunLog off = drive(params(false), kPillars, {0, 0}, 0.0, {7.0, 0.3}, 600);
  const RunLog on = drive(params(true, false), kPillars, {0, 0}, 0.0, {7.0, 0.3}, 600);
  ASSERT_EQ(off.steps.size(), on.steps.size());
  ASSERT_GT(off.steps.size(), 50U);
  EXPECT_EQ(off.steps.back().out.state, NavState::kArrived);
  for (std::size_t k = 0; k < off.steps.size(); ++k) {
    ASSERT_EQ(off.steps[k].out.delta_speed_mps, on.steps[k].out.delta_speed_mps) << "step " << k;
    ASSERT_EQ(off.steps[k].out.delta_heading_rad, on.steps[k].out.delta_heading_rad) << "step " << k;
  }
  EXPECT_FALSE(on.yielded);
}

// The same pillars with the approach cue on: it may slow the robot near a
// pillar, but it arrives, within 5 % of the steps, and never yields.
TEST(NavTracking, StaticWorldWithTheApproachCueStillArrives) {
  const RunLog off = drive(params(false), kPillars, {0, 0}, 0.0, {7.0, 0.3}, 600);
  const RunLog on = drive(params(true, true), kPillars, {0, 0}, 0.0, {7.0, 0.3}, 600);
  ASSERT_EQ(off.steps.back().out.state, NavState::kArrived);
  EXPECT_EQ(on.steps.back().out.state, NavState::kArrived);
  EXPECT_LE(on.steps.size(), off.steps.size() * 105 / 100);
  EXPECT_FALSE(on.yielded);
}

// A mover head-on: with tracking, the velocity controller is fed its
// predicted clearance (0: a collision course) and brakes while the mover is
// still far beyond the scan cylinder; without, the robot keeps going.
TEST(NavTracking, HeadOnMoverMakesTheVelocityDrop) {
  const std::vector<Circle> world{{{6.0, 0.0}, 0.25, {-0.4, 0.0}}};
  const RunLog off = drive(params(false), world, {0, 0}, 0.0, {9.0, 0.0}, 120);
  const RunLog on = drive(params(true), world, {0, 0}, 0.0, {9.0, 0.0}, 120);
  // The first step at which the mover's surface is within 2.5 m of the
  // ring (beyond the 2 m scan cylinder): the speeds then.
  const auto speed_at = [&](const RunLog& log) {
    for (const StepLog& s : log.steps) {
      const double t = static_cast<double>(&s - log.steps.data()) * kDt;
      if ((world[0].at(t) - s.position).norm() - 0.25 - kRobotRadius <= 2.5) return s.speed;
    }
    return -1.0;
  };
  const double v_off = speed_at(off), v_on = speed_at(on);
  ASSERT_GE(v_off, 0.0);
  ASSERT_GE(v_on, 0.0);
  EXPECT_GT(v_off, 0.4) << "without tracking nothing is seen to brake for";
  EXPECT_LT(v_on, v_off - 0.2) << "with tracking the robot brakes for where the mover will be";
}

// A robot standing at its goal (arrived, halted) with a mover coming
// straight at it: with tracking it yields (moves aside across the mover's
// path) and is not touched; without, the mover runs into it.
TEST(NavTracking, StationaryRobotYieldsToAMoverOnACollisionCourse) {
  const std::vector<Circle> world{{{0.0, 3.8}, 0.25, {0.0, -0.45}}, {{-1.6, 0.4}, 0.3}};
  const RunLog off = drive(params(false), world, {0, 0}, 0.0, {0.0, 0.0}, 200, false);
  const RunLog on = drive(params(true), world, {0, 0}, 0.0, {0.0, 0.0}, 200, false);
  EXPECT_FALSE(off.yielded);
  EXPECT_LE(off.min_gap_m, 0.0) << "the scenario must be a collision course without tracking";
  EXPECT_TRUE(on.yielded);
  EXPECT_GT(on.min_gap_m, 0.0) << "tracking on: the robot moved aside in time";
  // Aside: away from the pillar on its left-hand side (-x), so towards +x.
  EXPECT_GT(on.steps.back().position.x(), 0.3);
}

}  // namespace
}  // namespace fzm::navigator
