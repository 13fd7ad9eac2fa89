// The guard (docs/navigator.md, "The guard"): every behaviour's speed capped
// so that braking stops short of what the ring sees ahead — and of what it
// saw a moment ago between its beams.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "fzm/navigator/navigator.hpp"

namespace fzm::navigator {
namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();

NavigatorParams with_guard(bool on, double memory_s = 1.0) {
  NavigatorParams p = load_params(FZM_SOURCE_DIR "/config/navigator.yaml");
  p.guard.enabled = on;
  p.guard.memory_s = memory_s;
  return p;
}

// 16 beams from straight ahead, CCW; readings are clearances from the ring.
StepInput at(double t, double x, double speed, const std::vector<float>& ranges) {
  StepInput in;
  in.time_s = t;
  in.dt_s = 0.05;
  in.x_m = x;
  in.speed_mps = speed;
  in.scan = {0.0, 2 * std::numbers::pi / 16, 0.02, 5.0, ranges};
  return in;
}

Goal ahead() {
  Goal g;
  g.id = 1;
  g.x_m = 5.0;
  g.max_speed_mps = 0.6;
  return g;
}

TEST(NavGuard, CapsTheSpeedShortOfAReturnAhead) {
  // Something 0.2 m ahead of the ring at 0.6 m/s: whatever the direction
  // the steering picks (|dh| <= 0.5 rad), the footprint + 3 cm meets it
  // within 0.21 m: cap sqrt(2 * 0.5 * (0.21 - 0.05)) = 0.4 m/s < 0.6.
  std::vector<float> ranges(16, kInfF);
  ranges[0] = 0.2F;
  const NavigatorParams off_p = with_guard(false), on_p = with_guard(true);
  const ControllerSet c = load_controllers(off_p);
  Navigator off(off_p, c), on(on_p, c);
  off.set_goal(ahead());
  on.set_goal(ahead());
  const StepOutput a = off.step(at(0.0, 0.0, 0.6, ranges)), b = on.step(at(0.0, 0.0, 0.6, ranges));
  EXPECT_FALSE(a.guarded);
  EXPECT_TRUE(b.guarded);
  EXPECT_LE(b.delta_speed_mps, a.delta_speed_mps);
  EXPECT_DOUBLE_EQ(b.delta_speed_mps, -on_p.max_delta_speed_mps);  // braking as hard as a step allows
  EXPECT_DOUBLE_EQ(b.delta_heading_rad, a.delta_heading_rad);      // the direction is the behaviour's
}

TEST(NavGuard, LeavesAFreeWayAlone) {
  const std::vector<float> ranges(16, kInfF);
  const NavigatorParams off_p = with_guard(false), on_p = with_guard(true);
  const ControllerSet c = load_controllers(off_p);
  Navigator off(off_p, c), on(on_p, c);
  off.set_goal(ahead());
  on.set_goal(ahead());
  for (int k = 0; k < 20; ++k) {
    const StepOutput a = off.step(at(0.05 * k, 0.0, 0.3, ranges)),
                     b = on.step(at(0.05 * k, 0.0, 0.3, ranges));
    EXPECT_FALSE(b.guarded);
    EXPECT_EQ(a.delta_speed_mps, b.delta_speed_mps);
    EXPECT_EQ(a.delta_heading_rad, b.delta_heading_rad);
  }
}

TEST(NavGuard, WhatTheRingSawBetweenItsBeamsCounts) {
  // A thin post 0.3 m ahead of the ring (0.65 m from the centre) is seen by
  // beam 0, then falls between the beams. 0.025 m on, the remembered post is
  // 0.625 - 0.38 = 0.245 m along: cap sqrt(2 * 0.5 * 0.195) = 0.44 < 0.5.
  std::vector<float> seen(16, kInfF), unseen(16, kInfF);
  seen[0] = 0.3F;
  const ControllerSet c = load_controllers(with_guard(true));
  Navigator remembering(with_guard(true, 1.0), c), forgetting(with_guard(true, 0.0), c);
  remembering.set_goal(ahead());
  forgetting.set_goal(ahead());
  remembering.step(at(0.0, 0.0, 0.5, seen));
  forgetting.step(at(0.0, 0.0, 0.5, seen));
  EXPECT_TRUE(remembering.step(at(0.05, 0.025, 0.5, unseen)).guarded);
  EXPECT_FALSE(forgetting.step(at(0.05, 0.025, 0.5, unseen)).guarded);
  // Past memory_s the post is forgotten.
  EXPECT_FALSE(remembering.step(at(1.2, 0.025, 0.5, unseen)).guarded);
}

TEST(NavGuard, WhatIsAheadMayCloseByItself) {
  // A return 0.6 m ahead of the ring (0.95 m from the centre) at 0.3 m/s.
  // Standing still it leaves the speed alone; closing at w = 1 m/s the
  // robot must stop before they meet: with c its speed, a = 0.5 m/s^2 and
  // the gap g, c^2 / 2a + w c / a <= g, i.e. c <= sqrt(w^2 + 2 a g) - w.
  std::vector<float> ranges(16, kInfF);
  ranges[0] = 0.6F;
  NavigatorParams still_p = with_guard(true), closing_p = with_guard(true);
  closing_p.guard.ahead_closing_mps = 1.0;
  const ControllerSet c = load_controllers(still_p);
  Navigator still(still_p, c), closing(closing_p, c);
  still.set_goal(ahead());
  closing.set_goal(ahead());
  const StepOutput a = still.step(at(0.0, 0.0, 0.3, ranges)), b = closing.step(at(0.0, 0.0, 0.3, ranges));
  EXPECT_FALSE(a.guarded);
  ASSERT_TRUE(b.guarded);
  EXPECT_DOUBLE_EQ(b.delta_heading_rad, a.delta_heading_rad);  // the direction is the behaviour's
  // Where the footprint + 3 cm meets the return along the new direction.
  const double dh = b.delta_heading_rad, centre = 0.35 + static_cast<double>(ranges[0]), reach = 0.38;
  const double across = centre * std::sin(dh);
  ASSERT_LT(std::abs(across), reach);
  const double gap = centre * std::cos(dh) - std::sqrt(reach * reach - across * across) - 0.05;
  const double cap = std::sqrt(1.0 + 2.0 * 0.5 * gap) - 1.0;
  EXPECT_NEAR(b.delta_speed_mps, cap - 0.3, 1e-9);
  EXPECT_GT(b.delta_speed_mps, -closing_p.max_delta_speed_mps);  // within one step's braking
}

TEST(NavGuard, ParametersAreReadAndChecked) {
  std::ifstream in(FZM_SOURCE_DIR "/config/navigator.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const NavigatorParams p =
      parse_params(text + "\nguard:\n  enabled: true\n  brake_mps2: 0.8\n  memory_s: 0.5\n", "guard.yaml",
                   FZM_SOURCE_DIR "/config");
  EXPECT_TRUE(p.guard.enabled);
  EXPECT_DOUBLE_EQ(p.guard.brake_mps2, 0.8);
  EXPECT_DOUBLE_EQ(p.guard.memory_s, 0.5);
  EXPECT_DOUBLE_EQ(p.guard.margin_m, 0.03);          // the default
  EXPECT_DOUBLE_EQ(p.guard.ahead_closing_mps, 0.0);  // the default: what is ahead stands still
  EXPECT_THROW(parse_params(text + "\nguard:\n  brake_mps2: -1\n", "guard.yaml", FZM_SOURCE_DIR "/config"),
               ParamError);
  EXPECT_THROW(
      parse_params(text + "\nguard:\n  ahead_closing_mps: -0.5\n", "guard.yaml", FZM_SOURCE_DIR "/config"),
      ParamError);
}

}  // namespace
}  // namespace fzm::navigator
