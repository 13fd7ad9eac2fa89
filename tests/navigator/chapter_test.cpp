// The two named configurations (docs/navigator.md, "Two configurations"):
// `chapter` (config/navigator_chapter.yaml) is the chapter's §4 navigator
// with every addition of the project off; `shipped` (config/navigator.yaml)
// is the product. The files differ in exactly the five additions' switches,
// and each switch is shown off by a navigator step against the controllers'
// own output (hand-computed where the shipped tests computed it).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "fzm/navigator/navigator.hpp"

namespace fzm::navigator {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr double kDt = 0.05;

NavigatorParams shipped() {
  return load_params(FZM_SOURCE_DIR "/config/navigator.yaml");
}
NavigatorParams chapter() {
  return load_params(FZM_SOURCE_DIR "/config/navigator_chapter.yaml");
}

std::map<std::string, std::string> values(const NavigatorParams& p) {
  std::map<std::string, std::string> out;
  for (const auto& row : param_values(p)) out[row.key] = row.fallback;
  return out;
}

// A 16-beam ring (beam 0 dead ahead, CCW), clear but for `beam` at `range`.
struct Ring {
  std::vector<float> ranges = std::vector<float>(16, kInfF);
  ScanView view() const { return {0.0, 2 * std::numbers::pi / 16, 0.02, 5.0, ranges}; }
};

Goal goal_at(double x, double y) {
  Goal g;
  g.id = 1;
  g.x_m = x;
  g.y_m = y;
  g.tolerance_m = 0.2;
  g.max_speed_mps = 0.5;
  return g;
}

StepInput input(const Ring& ring, double speed, double heading = 0.0, double t = 0.0) {
  StepInput in;
  in.time_s = t;
  in.dt_s = kDt;
  in.heading_rad = heading;
  in.speed_mps = speed;
  in.scan = ring.view();
  return in;
}

// The chapter's file is the shipped file with the five switches turned, and
// nothing else: so "chapter + one addition" in the ablation is the chapter
// with that addition exactly as shipped.
TEST(NavChapter, DiffersFromShippedInTheAdditionsOnly) {
  const NavigatorParams c = chapter(), s = shipped();
  EXPECT_EQ(c.steering.file, s.steering.file);
  EXPECT_EQ(c.velocity.file, s.velocity.file);
  const auto vc = values(c), vs = values(s);
  ASSERT_EQ(vc.size(), vs.size());
  std::set<std::string> differ;
  for (const auto& [key, value] : vc) {
    if (vs.at(key) != value) differ.insert(key);
  }
  const std::set<std::string> additions{"distance_offset_m", "commit.enabled", "velocity.obstacle_sector_deg",
                                        "creep_speed_mps", "escape.enabled"};
  EXPECT_EQ(differ, additions);
}

// Every addition off, one by one; and on in the shipped file (else the
// switch named here would not be the one that matters).
TEST(NavChapter, EveryAdditionIsOff) {
  const NavigatorParams c = chapter(), s = shipped();
  // 1. Distance offset: d = the measured clearance.
  EXPECT_EQ(c.distance_offset_m, 0.0);
  EXPECT_DOUBLE_EQ(s.distance_offset_m, 0.2);
  // 2. Turn commitment: the steering output's sign is the controller's.
  EXPECT_FALSE(c.commit.enabled);
  EXPECT_TRUE(s.commit.enabled);
  // 3. The velocity controller's d: the nearest obstacle in the whole
  //    cylinder, as the steering controller's (§4.1 names one d for both).
  EXPECT_EQ(c.velocity.obstacle_sector_deg, 360.0);
  EXPECT_DOUBLE_EQ(s.velocity.obstacle_sector_deg, 120.0);
  // 4. Creep: no floor on the speed.
  EXPECT_EQ(c.creep_speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(s.creep_speed_mps, 0.05);
  // 5. Escape: none.
  EXPECT_FALSE(c.escape.enabled);
  EXPECT_TRUE(s.escape.enabled);
  EXPECT_EQ(s.escape.behavior, "plan");
  // Both controllers (Fig. 9 (b)), as shipped.
  EXPECT_EQ(c.speed_mode, SpeedMode::kFuzzy);
  const ControllerSet controllers = load_controllers(c);
  Navigator nav(c, controllers);
  EXPECT_EQ(nav.active_behavior(), "fuzzy");
}

// 1. Offset. Obstacle dead ahead at a clearance of 0.45 m, goal ahead: the
// chapter feeds d = 0.45 (very_close 0.5, close 0.5): (-0.6 - 0.35) / 2 =
// -0.475 rad (NavShipped.SteeringAwayFromObstacles); shipped feeds 0.65.
TEST(NavChapter, DistanceIsTheClearance) {
  Ring ring;
  ring.ranges[0] = 0.45f;
  for (const bool is_chapter : {true, false}) {
    const NavigatorParams p = is_chapter ? chapter() : shipped();
    const ControllerSet controllers = load_controllers(p);
    Navigator nav(p, controllers);
    nav.set_goal(goal_at(5.0, 0.0));
    const auto out = nav.step(input(ring, 0.3));
    if (is_chapter) {
      EXPECT_NEAR(out.delta_heading_rad, -0.475, 1e-6);  // 0.45f: the ring is float
    } else {
      ControllerSet c = load_controllers(p);
      EXPECT_NEAR(out.delta_heading_rad, c.steering.delta_heading(0.45f + 0.2, 0.0, 0.0), 1e-12);
      EXPECT_GT(std::abs(out.delta_heading_rad + 0.475), 0.05);
    }
  }
}

// 2. Commitment. Obstacle dead ahead at 0.2 m: with the goal ahead the rules
// turn right (-0.6); a few degrees further the same slice turns left. The
// chapter follows the controller both steps; shipped keeps the first turn.
TEST(NavChapter, SteeringIsTheControllersOutput) {
  Ring ring;
  ring.ranges[0] = 0.2f;
  ControllerSet probe = load_controllers(chapter());
  ASSERT_NEAR(probe.steering.delta_heading(0.2, 0.0, 0.0), -0.6, 1e-12);
  // theta = heading - bearing (bearing 0): a heading where the slice turns left.
  double flip = std::numeric_limits<double>::quiet_NaN();
  for (double h = -0.01; h > -0.6; h -= 0.01) {
    if (probe.steering.delta_heading(0.2, h, 0.0) > 0.1) {
      flip = h;
      break;
    }
  }
  ASSERT_TRUE(std::isfinite(flip)) << "the forward slice never turns left at 0.2 m";
  const double left = probe.steering.delta_heading(0.2, flip, 0.0);
  for (const bool is_chapter : {true, false}) {
    const NavigatorParams p = is_chapter ? chapter() : shipped();
    const ControllerSet controllers = load_controllers(p);
    Navigator nav(p, controllers);
    nav.set_goal(goal_at(5.0, 0.0));
    const auto first = nav.step(input(ring, 0.3, 0.0, 0.0));
    const auto second = nav.step(input(ring, 0.3, flip, kDt));
    if (is_chapter) {
      EXPECT_NEAR(first.delta_heading_rad, -0.6, 1e-12);
      EXPECT_NEAR(second.delta_heading_rad, std::min(left, p.max_delta_heading_rad), 1e-12);
    } else {
      // shipped: d = 0.4 with the offset; the first turn is right, and kept.
      EXPECT_LT(first.delta_heading_rad, 0.0);
      EXPECT_LT(second.delta_heading_rad, 0.0);
    }
  }
}

// 3. The velocity input's sector. An obstacle behind (gamma = pi) at 0.45 m,
// goal 5 m ahead, 0.3 m/s: the chapter's d is 0.45 (very_close 0.5, close
// 0.5; goal very_far): (-1 - 0.5) / 2 m/s^2 * 0.05 s = -0.0375 m/s. Shipped
// looks in the frontal 120 degrees only: nothing, very_far: +0.05 m/s.
TEST(NavChapter, VelocityInputIsTheNearestObstacleAnywhere) {
  Ring ring;
  ring.ranges[8] = 0.45f;
  for (const bool is_chapter : {true, false}) {
    const NavigatorParams p = is_chapter ? chapter() : shipped();
    const ControllerSet controllers = load_controllers(p);
    Navigator nav(p, controllers);
    nav.set_goal(goal_at(5.0, 0.0));
    const auto out = nav.step(input(ring, 0.3));
    EXPECT_NEAR(out.delta_speed_mps, is_chapter ? -0.0375 : 0.05, 1e-6)
        << (is_chapter ? "chapter" : "shipped");
  }
}

// 4. Creep. Halted 0.3 m from the goal, nothing in the cylinder: goal
// very_close 2/3 (negative_low, -0.2 m/s^2) and close 1/3 (nil) over a
// very_far obstacle: -0.2 * 2/3 * 0.05 = -0.00667 m/s, which a halted robot
// cannot follow (no reversing): Δv = 0, it stays halted short of the goal.
// Shipped creeps: +0.05 m/s.
TEST(NavChapter, NoCreepAndNoReversing) {
  const Ring clear;
  ControllerSet probe = load_controllers(chapter());
  ASSERT_NEAR(probe.velocity.delta_speed(3.0, 0.3, kDt), -0.2 * 2.0 / 3.0 * kDt, 1e-12);
  for (const bool is_chapter : {true, false}) {
    const NavigatorParams p = is_chapter ? chapter() : shipped();
    const ControllerSet controllers = load_controllers(p);
    Navigator nav(p, controllers);
    nav.set_goal(goal_at(0.3, 0.0));
    const auto out = nav.step(input(clear, 0.0));
    EXPECT_EQ(out.state, NavState::kMoving);
    EXPECT_NEAR(out.delta_speed_mps, is_chapter ? 0.0 : 0.05, 1e-12) << (is_chapter ? "chapter" : "shipped");
  }
  // No reversing in the chapter's configuration either: 0.02 m/s with an
  // obstacle 0.1 m ahead (negative_high, -0.05 m/s this step) stops at 0.
  Ring close;
  close.ranges[0] = 0.1f;
  const NavigatorParams p = chapter();
  const ControllerSet controllers = load_controllers(p);
  Navigator nav(p, controllers);
  nav.set_goal(goal_at(5.0, 0.0));
  EXPECT_NEAR(nav.step(input(close, 0.02)).delta_speed_mps, -0.02, 1e-15);
}

// 5. Escape. Halted short of the goal for stuck.halted_s (2 s, the same in
// both files): the chapter reports stuck and keeps seeking; shipped escapes.
TEST(NavChapter, StuckIsReportedNotEscaped) {
  const Ring clear;
  for (const bool is_chapter : {true, false}) {
    const NavigatorParams p = is_chapter ? chapter() : shipped();
    ASSERT_DOUBLE_EQ(p.stuck.halted_s, 2.0);
    const ControllerSet controllers = load_controllers(p);
    Navigator nav(p, controllers);
    nav.set_goal(goal_at(5.0, 0.0));
    std::set<NavState> seen;
    for (int k = 0; k <= 60; ++k) seen.insert(nav.step(input(clear, 0.0, 0.0, k * kDt)).state);
    if (is_chapter) {
      EXPECT_EQ(seen, (std::set<NavState>{NavState::kMoving, NavState::kStuck}));
      EXPECT_EQ(nav.active_behavior(), "fuzzy");
    } else {
      EXPECT_EQ(seen.count(NavState::kEscaping), 1u);
      EXPECT_EQ(nav.active_behavior(), "plan");
    }
  }
}

}  // namespace
}  // namespace fzm::navigator
