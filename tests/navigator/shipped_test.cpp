// The navigator with the shipped parameter file and the chapter's shipped
// controllers (config/controllers/), on cases worked out by hand from the
// sets and tables in those files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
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

NavigatorParams shipped() {
  return load_params(FZM_SOURCE_DIR "/config/navigator.yaml");
}

TEST(NavShipped, ParameterFileAndControllersLoad) {
  const NavigatorParams p = shipped();
  EXPECT_EQ(p.speed_mode, SpeedMode::kFuzzy);
  // Escape on: the product (docs/navigator.md, choices); --escape off is the
  // chapter's plain navigator.
  EXPECT_TRUE(p.escape.enabled);
  EXPECT_EQ(p.escape.side, 0);
  EXPECT_DOUBLE_EQ(p.footprint_radius_m, 0.35);
  const ControllerSet c = load_controllers(p);
  EXPECT_DOUBLE_EQ(c.steering.distance_far_m(), 3.0);
  EXPECT_DOUBLE_EQ(c.velocity.distance_far_m(), 3.0);
  Navigator nav(p, c);
  EXPECT_EQ(nav.active_behavior(), "fuzzy");
}

// A broken controller file is reported at its own file, line, column and
// field (the error used to lose the field and the column on the way).
TEST(NavShipped, ABrokenControllerFileNamesItsOwnLineAndField) {
  const auto dir = std::filesystem::temp_directory_path() / ("fzm-nav-ctl-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "steering.yaml";
  NavigatorParams p = shipped();
  // The shipped steering file with its first `range:` misspelt.
  std::ifstream in(p.steering.file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto key = text.find("\n    range:");  // a key, not a comment
  ASSERT_NE(key, std::string::npos);
  const auto at = key + 5;
  text.replace(at, 6, "rnge:");
  const int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  std::ofstream(file) << text;
  p.steering.file = file.string();
  try {
    load_controllers(p);
    ADD_FAILURE() << "a controller file with an unknown key loaded";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.line(), line);
    EXPECT_GT(e.column(), 0);
    EXPECT_NE(e.field().find(".rnge"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Steering, no obstacle (d = 3: very_far; gamma = far_left):
//  theta = -1.5 (far_right: heading right of the goal) -> left_very_big +0.6;
//  theta = -0.275: quite_right 0.5, close_right 0.5 -> (0.15 + 0.05) / 2 = 0.10;
//  theta = +0.6: quite_left 0.5, left 0.5 -> (-0.15 - 0.35) / 2 = -0.25.
TEST(NavShipped, SteeringTowardsTheGoal) {
  ControllerSet c = load_controllers(shipped());
  EXPECT_NEAR(c.steering.delta_heading(3.0, -1.5, std::numbers::pi / 2), 0.6, 1e-12);
  EXPECT_NEAR(c.steering.delta_heading(3.0, -0.275, std::numbers::pi / 2), 0.10, 1e-12);
  EXPECT_NEAR(c.steering.delta_heading(3.0, 0.6, std::numbers::pi / 2), -0.25, 1e-12);
}

// Obstacle dead ahead (gamma = 0: forward) very close (0.2), goal ahead:
// right_very_big (-0.6); at 0.45 m (very_close 0.5, close 0.5):
// (-0.6 - 0.35) / 2 = -0.475. Obstacle very close on the far left (Table 2),
// goal far on the left (theta = -1.5): right_big (-0.35).
TEST(NavShipped, SteeringAwayFromObstacles) {
  ControllerSet c = load_controllers(shipped());
  EXPECT_NEAR(c.steering.delta_heading(0.2, 0.0, 0.0), -0.6, 1e-12);
  EXPECT_NEAR(c.steering.delta_heading(0.45, 0.0, 0.0), -0.475, 1e-12);
  EXPECT_NEAR(c.steering.delta_heading(0.2, -1.5, std::numbers::pi / 2), -0.35, 1e-12);
}

// Velocity (m/s^2, times dt = 0.05 s):
//  d = 3 (very_far), d_g = 5 (very_far): positive_high 1.0 -> +0.05 m/s;
//  d = 3, d_g = 0.75: close 0.5 (nil), far 0.5 (positive 0.5) -> 0.25 -> +0.0125;
//  d = 0.45 (very_close 0.5, close 0.5), d_g = 5: (-1 - 0.5) / 2 -> -0.0375.
TEST(NavShipped, VelocityTable3) {
  ControllerSet c = load_controllers(shipped());
  EXPECT_NEAR(c.velocity.delta_speed(3.0, 5.0, 0.05), 0.05, 1e-12);
  EXPECT_NEAR(c.velocity.delta_speed(3.0, 0.75, 0.05), 0.0125, 1e-12);
  EXPECT_NEAR(c.velocity.delta_speed(0.45, 5.0, 0.05), -0.0375, 1e-12);
}

// A whole step: robot at the origin heading +x, goal at (0, 5) (beta = 90
// deg, theta = -90 deg: far_right plateau), clear ring: +0.6 rad (within the
// 35 deg limit), +0.05 m/s.
TEST(NavShipped, WholeStep) {
  const NavigatorParams p = shipped();
  Navigator nav(p, load_controllers(p));
  Goal g;
  g.id = 3;
  g.x_m = 0.0;
  g.y_m = 5.0;
  g.tolerance_m = 0.3;
  g.max_speed_mps = 0.5;
  nav.set_goal(g);
  const std::vector<float> clear(16, kInfF);
  StepInput in;
  in.dt_s = 0.05;
  in.scan = {0.0, 2 * std::numbers::pi / 16, 0.02, 5.0, clear};
  const auto out = nav.step(in);
  EXPECT_EQ(out.state, NavState::kMoving);
  EXPECT_NEAR(out.delta_heading_rad, 0.6, 1e-12);
  EXPECT_NEAR(out.delta_speed_mps, 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(out.distance_to_goal_m, 5.0);
}

}  // namespace
}  // namespace fzm::navigator
