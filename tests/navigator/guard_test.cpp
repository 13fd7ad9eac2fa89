// The guard (docs/navigator.md, "The guard"): every behaviour's speed capped
// so that braking stops short of what the ring sees ahead — and of what it
// saw a moment ago between its beams.
#include <gtest/gtest.h>

#include <array>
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

TEST(NavGuard, NeverOutrunsWhatTheRingMayNotHaveSeen) {
  // A free ring at 0.5 m/s. With guard.unseen_clearance_m = 0.2 a body may
  // lie between the beams until 0.2 m near: the speed is capped at
  // sqrt(2 * 0.5 * 0.2) = 0.447 m/s, whatever the ring reads. Below the cap
  // the commands are untouched. (0.5 - 0.447 is within one step's 0.1 m/s.)
  const std::vector<float> free_way(16, kInfF);
  NavigatorParams blind_p = with_guard(true);
  blind_p.guard.unseen_clearance_m = 0.2;
  const ControllerSet c = load_controllers(blind_p);
  Navigator seeing(with_guard(true), c), blind(blind_p, c);
  seeing.set_goal(ahead());
  blind.set_goal(ahead());
  const StepOutput a = seeing.step(at(0.0, 0.0, 0.5, free_way)), b = blind.step(at(0.0, 0.0, 0.5, free_way));
  EXPECT_FALSE(a.guarded);
  ASSERT_TRUE(b.guarded);
  EXPECT_NEAR(0.5 + b.delta_speed_mps, std::sqrt(2.0 * 0.5 * 0.2), 1e-12);
  EXPECT_DOUBLE_EQ(b.delta_heading_rad, a.delta_heading_rad);  // the direction is the behaviour's
  Navigator seeing_slow(with_guard(true), c), blind_slow(blind_p, c);
  seeing_slow.set_goal(ahead());
  blind_slow.set_goal(ahead());
  const StepOutput d = seeing_slow.step(at(0.0, 0.0, 0.3, free_way)),
                   e = blind_slow.step(at(0.0, 0.0, 0.3, free_way));
  ASSERT_LT(0.3 + d.delta_speed_mps, std::sqrt(2.0 * 0.5 * 0.2));
  EXPECT_FALSE(e.guarded);
  EXPECT_EQ(e.delta_speed_mps, d.delta_speed_mps);
}

// guard.measured_closing_min_mps: a return whose range shrinks between
// scans by more than the robot's own displacement explains. A closing
// counts from the second scan that measures it.
NavigatorParams with_measured_closing() {
  NavigatorParams p = with_guard(true);
  p.guard.measured_closing_min_mps = 0.2;
  return p;
}

std::vector<float> side_return(float range, std::size_t beam = 2) {
  std::vector<float> ranges(16, kInfF);
  ranges[beam] = range;  // beam 2: 45 deg to the left
  return ranges;
}

// Steps k = 0, 1, ... 0.05 s apart at 0.2 m/s (0.01 m a step along x), the
// ring's heading `headings[k]` (0 when not given); the last step's output.
StepOutput drive(Navigator& nav, const std::vector<std::vector<float>>& scans,
                 const std::vector<double>& headings = {}) {
  StepOutput out;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    StepInput in = at(0.05 * static_cast<double>(k), 0.01 * static_cast<double>(k), 0.2, scans[k]);
    in.heading_rad = k < headings.size() ? headings[k] : 0.0;
    out = nav.step(in);
  }
  return out;
}

TEST(NavGuard, AReturnClosingFromTheSideIsShedBeforeItArrives) {
  // The return 45 deg to the left comes 0.08 m nearer each step (0.36,
  // 0.28, 0.20 m); the robot's own displacement explains 0.01 cos 45 deg of
  // each, so it closes by itself at w = (0.08 - 0.00707) / 0.05 = 1.46 m/s.
  // With beta its bearing from the new direction of travel, the robot's
  // speed toward it, v cos(beta), must be shed before they meet:
  // v cos(beta) <= sqrt(w^2 + 2 a g) - w, g = 0.20 - 0.05.
  const NavigatorParams p = with_measured_closing();
  const ControllerSet c = load_controllers(p);
  const double own = 0.01 * std::cos(std::numbers::pi / 4);
  Navigator once(p, c), closing(p, c), still(p, c);
  for (Navigator* n : {&once, &closing, &still}) n->set_goal(ahead());
  // One scan's closing is not yet counted.
  EXPECT_FALSE(drive(once, {side_return(0.28F), side_return(0.20F)}).guarded);
  // The same last scan after ones of a body at rest (nearer by the robot's
  // own displacement only): nothing closes.
  const auto rest = [&](int k) { return side_return(static_cast<float>(0.20 + k * own)); };
  EXPECT_FALSE(drive(still, {rest(2), rest(1), rest(0)}).guarded);
  const StepOutput b = drive(closing, {side_return(0.36F), side_return(0.28F), side_return(0.20F)});
  ASSERT_TRUE(b.guarded);
  const double w = (0.28 - 0.20 - own) / 0.05, gap = 0.20 - 0.05;
  const double bound = std::sqrt(w * w + 2.0 * 0.5 * gap) - w;
  const double beta = std::numbers::pi / 4 - b.delta_heading_rad;
  ASSERT_GT(std::cos(beta), 0.0);
  EXPECT_NEAR(b.delta_speed_mps, bound / std::cos(beta) - 0.2, 1e-6);
  EXPECT_GT(b.delta_speed_mps, -p.max_delta_speed_mps);  // within one step's braking
}

TEST(NavGuard, OnlyPlausibleClosingsFromTheSameDirectionAreCounted) {
  const NavigatorParams p = with_measured_closing();
  const ControllerSet c = load_controllers(p);
  const std::vector<std::vector<float>> closing = {side_return(0.36F), side_return(0.28F),
                                                   side_return(0.20F)};
  // The ring turned by 0.2 rad (half a beam's spacing) before the last
  // scan: beam 2 now points elsewhere, and an isolated return is compared
  // only along the same direction.
  Navigator turned(p, c), nearly(p, c);
  turned.set_goal(ahead());
  nearly.set_goal(ahead());
  EXPECT_FALSE(drive(turned, closing, {0.0, 0.0, 0.2}).guarded);
  // Turned by 0.04 rad (within an eighth of the spacing): the same direction.
  EXPECT_TRUE(drive(nearly, closing, {0.0, 0.0, 0.04}).guarded);
  // 0.22 m nearer in one scan (4.3 m/s) after a steady closing: another
  // surface came into the beam, above guard.measured_closing_max_mps.
  Navigator edge(p, c);
  edge.set_goal(ahead());
  EXPECT_FALSE(drive(edge, {side_return(0.40F), side_return(0.32F), side_return(0.10F)}).guarded);
  // Off (the default): the closing return is not counted.
  NavigatorParams off_p = p;
  off_p.guard.measured_closing_min_mps = 0.0;
  Navigator off(off_p, c);
  off.set_goal(ahead());
  EXPECT_FALSE(drive(off, closing).guarded);
  EXPECT_TRUE(off.beam_closing().empty());
}

TEST(NavGuard, WhatClosesFromNearByIsNotTurnedToward) {
  // A box 0.15 m off the ring 45 deg to the right turns the behaviour left,
  // toward a return abeam on the left (90 deg) that closes by itself (0.61,
  // 0.55, 0.49 m: 1.2 m/s). With guard.closing_turn_m 0.5 the turn is withheld;
  // off, it is not.
  NavigatorParams on_p = with_measured_closing(), off_p = on_p;
  on_p.guard.closing_turn_m = 0.5;
  const ControllerSet c = load_controllers(on_p);
  std::vector<std::vector<float>> scans;
  for (const float r : {0.61F, 0.55F, 0.49F}) {
    scans.push_back(side_return(r, 4));
    scans.back()[14] = 0.15F;
  }
  Navigator on(on_p, c), off(off_p, c);
  on.set_goal(ahead());
  off.set_goal(ahead());
  const StepOutput turned = drive(off, scans), kept = drive(on, scans);
  ASSERT_GT(turned.delta_heading_rad, 0.0);  // toward the closing return's side
  EXPECT_TRUE(kept.guarded);
  EXPECT_EQ(kept.delta_heading_rad, 0.0);
  // Farther than closing_turn_m: left alone.
  NavigatorParams near_p = on_p;
  near_p.guard.closing_turn_m = 0.45;
  Navigator farther(near_p, c);
  farther.set_goal(ahead());
  EXPECT_EQ(drive(farther, scans).delta_heading_rad, turned.delta_heading_rad);
}

// The 16 beams' clearances from the ring at (x, 0), its heading `heading`,
// to the wall x + y = `offset` (its normal 45 deg to the left of the
// direction of travel).
std::vector<float> oblique_wall(double x, double heading = 0.0, double offset = 1.2) {
  std::vector<float> ranges(16, kInfF);
  for (int b = 0; b < 16; ++b) {
    const double a = heading + 2 * std::numbers::pi * b / 16, den = std::cos(a) + std::sin(a);
    if (den > 1e-9) ranges[static_cast<std::size_t>(b)] = static_cast<float>((offset - x) / den - 0.35);
  }
  return ranges;
}

// Three scans 0.05 s apart at 0.6 m/s toward the oblique wall (0.03 m a
// step along x), the ring's headings and the wall's offsets given; the
// navigator after them.
void toward_wall(Navigator& nav, const std::array<double, 3>& heading, const std::array<double, 3>& offset,
                 const std::array<std::vector<float>, 3>* replaced = nullptr) {
  for (std::size_t k = 0; k < 3; ++k) {
    const double x = 0.03 * static_cast<double>(k);
    const std::vector<float> ranges = replaced ? (*replaced)[k] : oblique_wall(x, heading[k], offset[k]);
    StepInput in = at(0.05 * static_cast<double>(k), x, 0.6, ranges);
    in.heading_rad = heading[k];
    nav.step(in);
  }
}

TEST(NavGuard, AWallApproachedObliquelyDoesNotCloseByItself) {
  // At 0.6 m/s toward a wall at 45 deg, the beam at 90 deg (beam 4) reads
  // 0.03 m nearer each step though the robot moves across it: a return
  // taken for a point would close at 0.6 m/s by itself (beam 3, 67.5 deg:
  // 0.23 m/s). Its neighbours' returns lie on the same line: the wall, at
  // rest, where the beam meets it now.
  const NavigatorParams p = with_measured_closing();
  const ControllerSet c = load_controllers(p);
  const std::vector<float> before = oblique_wall(0.0), now = oblique_wall(0.03);
  const double own3 = 0.03 * std::cos(3 * std::numbers::pi / 8);
  ASSERT_GT((before[4] - now[4]) / 0.05, 0.5);
  ASSERT_GT((before[3] - now[3] - own3) / 0.05, 0.2);
  Navigator nav(p, c);
  nav.set_goal(ahead());
  toward_wall(nav, {0.0, 0.0, 0.0}, {1.2, 1.2, 1.2});
  ASSERT_EQ(nav.beam_closing().size(), 16U);
  for (std::size_t b = 0; b < 16; ++b) EXPECT_EQ(nav.beam_closing()[b], 0.0F) << "beam " << b;
  // A walker in front of that wall on beam 3, 0.35, 0.30 then 0.25 m from
  // the ring.
  std::array<std::vector<float>, 3> walker;
  for (std::size_t k = 0; k < 3; ++k) {
    walker[k] = oblique_wall(0.03 * static_cast<double>(k));
    walker[k][3] = static_cast<float>(0.35 - 0.05 * static_cast<double>(k));
  }
  Navigator seen(p, c);
  seen.set_goal(ahead());
  toward_wall(seen, {0.0, 0.0, 0.0}, {1.2, 1.2, 1.2}, &walker);
  // Of the explanations by a body at rest, the point (nearer by the
  // robot's displacement along the beam) explains the most, and what is
  // left is the walker's: (0.05 - 0.03 cos 67.5 deg) / 0.05 = 0.77 m/s.
  EXPECT_NEAR(seen.beam_closing()[3], (0.05 - own3) / 0.05, 1e-3);
}

TEST(NavGuard, ASurfaceIsComparedFromATurnedRing) {
  // The ring turns by 0.2 rad (half the beams' spacing) before the last
  // scan: no beam points where one of the last scan did, but each meets the
  // line through two neighbouring returns of the last scan. The wall at
  // rest: nothing closes; the wall 0.05 / sqrt(2) m nearer along its
  // normal each step (0.71 m/s): the beams that meet it see it close.
  const NavigatorParams p = with_measured_closing();
  const ControllerSet c = load_controllers(p);
  const auto closing_beams = [&](double step) {
    Navigator nav(p, c);
    nav.set_goal(ahead());
    toward_wall(nav, {0.0, 0.0, 0.2}, {1.2, 1.2 - step, 1.2 - 2 * step});
    int count = 0;
    for (const float w : nav.beam_closing()) count += w > 0.0F ? 1 : 0;
    return count;
  };
  EXPECT_EQ(closing_beams(0.0), 0);
  EXPECT_GE(closing_beams(0.05), 2);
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
  EXPECT_DOUBLE_EQ(p.guard.margin_m, 0.03);                 // the default
  EXPECT_DOUBLE_EQ(p.guard.ahead_closing_mps, 0.0);         // the default: what is ahead stands still
  EXPECT_DOUBLE_EQ(p.guard.measured_closing_min_mps, 0.0);  // the default: off
  EXPECT_DOUBLE_EQ(p.guard.unseen_clearance_m, 0.0);        // the default: off
  EXPECT_THROW(
      parse_params(text + "\nguard:\n  unseen_clearance_m: -0.2\n", "guard.yaml", FZM_SOURCE_DIR "/config"),
      ParamError);
  EXPECT_THROW(parse_params(text + "\nguard:\n  measured_closing_min_mps: -0.1\n", "guard.yaml",
                            FZM_SOURCE_DIR "/config"),
               ParamError);
  EXPECT_THROW(
      parse_params(text + "\nguard:\n  measured_closing_jump_m: 0\n", "guard.yaml", FZM_SOURCE_DIR "/config"),
      ParamError);
  EXPECT_THROW(parse_params(text + "\nguard:\n  brake_mps2: -1\n", "guard.yaml", FZM_SOURCE_DIR "/config"),
               ParamError);
  EXPECT_THROW(
      parse_params(text + "\nguard:\n  ahead_closing_mps: -0.5\n", "guard.yaml", FZM_SOURCE_DIR "/config"),
      ParamError);
}

}  // namespace
}  // namespace fzm::navigator
