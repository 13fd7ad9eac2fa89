// The parameter file: fields, defaults, relative paths, and errors that
// name the file, the line and the field.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fzm/navigator/conventions.hpp"
#include "fzm/navigator/params.hpp"

namespace fzm::navigator {
namespace {

const char* kMinimal = R"(steering:
  file: controllers/s.yaml
velocity:
  file: /abs/v.yaml
)";

TEST(NavParams, MinimalFileTakesDefaults) {
  const NavigatorParams p = parse_params(kMinimal, "nav.yaml", "/etc/fzm");
  EXPECT_EQ(p.source, "nav.yaml");
  EXPECT_EQ(p.steering.file, "/etc/fzm/controllers/s.yaml");
  EXPECT_EQ(p.velocity.file, "/abs/v.yaml");
  const NavigatorParams d;
  EXPECT_EQ(p.scan_radius_m, d.scan_radius_m);
  EXPECT_EQ(p.speed_mode, SpeedMode::kFuzzy);
  EXPECT_FALSE(p.escape.enabled);
  EXPECT_FALSE(p.no_obstacle_distance_m.has_value());
}

TEST(NavParams, EveryField) {
  const char* text = R"(steering:
  file: s.yaml
  inputs: {distance: d, goal_angle: th, obstacle_angle: ga}
  output: dtheta
  angle_unit: rad
velocity:
  file: v.yaml
  inputs: {distance: d, goal_distance: dg}
  output: dv
  output_scale: 0.05
  obstacle_sector_deg: 120
behaviors: {seek: fuzzy, escape: wall_follow}
speed_mode: steering_only
constant_speed_mps: 0.4
scan_radius_m: 2.0
no_obstacle: {distance_m: 3.5, angle_deg: -90}
arrival_tolerance_m: 0.25
default_max_speed_mps: 0.6
creep_speed_mps: 0.02
creep_clearance_m: 0.4
max_delta_heading_deg: 45
max_delta_speed_mps: 0.08
input_deadline_s: 0.3
command_valid_for_s: 0.4
footprint_radius_m: 0.3
stuck: {window_s: 6, min_progress_m: 0.2, halted_s: 1.5, halted_speed_mps: 0.01}
escape:
  enabled: true
  side: right
  pass_clearance_m: 0.08
  wall_distance_m: 0.5
  speed_mps: 0.2
  look_ahead_m: 0.7
  follow_radius_m: 1.2
  leave_margin_m: 0.4
  loop_radius_m: 0.5
  max_duration_s: 50
  stall_s: 12
  hit_memory_m: 0.8
  stall_distance_m: 0.6
  plan:
    resolution_m: 0.1
    window_m: 12
    max_range_m: 4
    inscribed_margin_m: 0.03
    inflation_m: 0.5
    cost_weight: 2
    replan_s: 1
    carrot_m: 0.4
    leave_clearance_m: 0.1
)";
  const NavigatorParams p = parse_params(text, "all.yaml", "/x");
  EXPECT_EQ(p.steering.goal_angle_input, "th");
  EXPECT_EQ(p.steering.obstacle_angle_input, "ga");
  EXPECT_EQ(p.steering.output, "dtheta");
  EXPECT_EQ(p.steering.angle_unit, AngleUnit::kRadians);
  EXPECT_EQ(p.velocity.goal_distance_input, "dg");
  EXPECT_DOUBLE_EQ(p.velocity.output_scale, 0.05);
  EXPECT_DOUBLE_EQ(p.velocity.obstacle_sector_deg, 120);
  EXPECT_EQ(p.speed_mode, SpeedMode::kConstant);
  EXPECT_DOUBLE_EQ(p.constant_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(*p.no_obstacle_distance_m, 3.5);
  EXPECT_DOUBLE_EQ(p.no_obstacle_angle_rad, geometry::deg2rad(-90));
  EXPECT_DOUBLE_EQ(p.max_delta_heading_rad, geometry::deg2rad(45));
  EXPECT_DOUBLE_EQ(p.stuck.window_s, 6);
  EXPECT_TRUE(p.escape.enabled);
  EXPECT_EQ(p.escape.side, -1);
  EXPECT_DOUBLE_EQ(p.escape.follow_radius_m, 1.2);
  EXPECT_DOUBLE_EQ(p.escape.max_duration_s, 50);
  EXPECT_DOUBLE_EQ(p.footprint_radius_m, 0.3);
  EXPECT_DOUBLE_EQ(p.stuck.halted_s, 1.5);
  EXPECT_DOUBLE_EQ(p.stuck.halted_speed_mps, 0.01);
  EXPECT_DOUBLE_EQ(p.escape.pass_clearance_m, 0.08);
  EXPECT_DOUBLE_EQ(p.escape.look_ahead_m, 0.7);
  EXPECT_DOUBLE_EQ(p.escape.loop_radius_m, 0.5);
  EXPECT_DOUBLE_EQ(p.escape.stall_s, 12);
  EXPECT_DOUBLE_EQ(p.escape.hit_memory_m, 0.8);
  EXPECT_DOUBLE_EQ(p.escape.stall_distance_m, 0.6);
  EXPECT_DOUBLE_EQ(p.escape.plan.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(p.escape.plan.window_m, 12);
  EXPECT_DOUBLE_EQ(p.escape.plan.max_range_m, 4);
  EXPECT_DOUBLE_EQ(p.escape.plan.inscribed_margin_m, 0.03);
  EXPECT_DOUBLE_EQ(p.escape.plan.inflation_m, 0.5);
  EXPECT_DOUBLE_EQ(p.escape.plan.cost_weight, 2);
  EXPECT_DOUBLE_EQ(p.escape.plan.replan_s, 1);
  EXPECT_DOUBLE_EQ(p.escape.plan.carrot_m, 0.4);
  EXPECT_DOUBLE_EQ(p.escape.plan.leave_clearance_m, 0.1);
  EXPECT_EQ(parse_params(std::string(kMinimal) + "escape: {side: auto}\n", "auto.yaml", "/x").escape.side, 0);
}

void expect_error(const std::string& text, const std::string& field, int line, const std::string& words) {
  try {
    parse_params(text, "bad.yaml", "/x");
    FAIL() << "accepted:\n" << text;
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("bad.yaml", 0), 0u) << e.what();
  }
}

TEST(NavParams, ErrorsNameFileLineAndField) {
  const std::string base = kMinimal;
  expect_error(base + "scan_radus_m: 1\n", "scan_radus_m", 5, "unknown key");
  expect_error(base + "escape:\n  enabled: maybe\n", "escape.enabled", 6, "true or false");
  expect_error(base + "speed_mode: fast\n", "speed_mode", 5, "steering_only");
  expect_error(base + "scan_radius_m: one\n", "scan_radius_m", 5, "expected a number, got 'one'");
  expect_error(base + "scan_radius_m: -1\n", "scan_radius_m", 5, "must be in (0, 10000]");
  // Issue 15: a footprint of 9.2e18 m was accepted without a word.
  expect_error(base + "footprint_radius_m: 9.2e18\n", "footprint_radius_m", 5, "must be in (0, 10]");
  expect_error(base + "stuck:\n  window_s: .nan\n", "stuck.window_s", 6, "expected a finite number");
  expect_error(base + "default_dt_s: 1e300\n", "default_dt_s", 5, "must be in (0, 86400]");
  expect_error(base + "stuck:\n  window_s: 0\n", "stuck.window_s", 6, "must be in (0, 86400]");
  expect_error(base + "escape: {side: up}\n", "escape.side", 5, "left or right");
  expect_error(base + "steering:\n  file: a\n", "steering", 5, "duplicate key");
  expect_error(base + "escape:\n  plan: {resolution: 1}\n", "escape.plan.resolution", 6, "unknown key");
  expect_error(base + "escape:\n  plan: {replan_s: 0}\n", "escape.plan.replan_s", 6, "must be in (0, 86400]");
  // 16 m of 1 mm cells: more than the 4096 a window may have.
  expect_error(base + "escape:\n  plan: {resolution_m: 0.001}\n", "escape.plan.window_m", 6, "4096 cells");
  expect_error("velocity:\n  file: v.yaml\n", "steering.file", 0, "missing");
  expect_error("steering: [1, 2\n", "", 2, "");
}

TEST(NavParams, MissingFileNamed) {
  try {
    load_params("/nonexistent/navigator.yaml");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/navigator.yaml: cannot open"), std::string::npos);
  }
}

// --escape: on / off switch the file's escape; a behaviour id also turns it on.
TEST(NavParams, EscapeOption) {
  NavigatorParams p;
  apply_escape_option(p, "on");
  EXPECT_TRUE(p.escape.enabled);
  EXPECT_EQ(p.escape.behavior, "wall_follow");
  apply_escape_option(p, "off");
  EXPECT_FALSE(p.escape.enabled);
  apply_escape_option(p, "plan");
  EXPECT_TRUE(p.escape.enabled);
  EXPECT_EQ(p.escape.behavior, "plan");
  EXPECT_THROW(apply_escape_option(p, ""), ParamError);
}

// docs/navigator.md's parameter table is the declaration's (src/params.cpp).
TEST(NavParams, DocsTableIsTheDeclaration) {
  std::ifstream in(FZM_SOURCE_DIR "/docs/navigator.md");
  ASSERT_TRUE(in);
  std::stringstream doc;
  doc << in.rdbuf();
  const auto block = config::generated_block(doc.str(), "navigator parameters");
  ASSERT_TRUE(block.has_value()) << "docs/navigator.md: no <!-- generated: navigator parameters --> block";
  EXPECT_EQ(*block, config::markdown_table(param_list()))
      << "docs/navigator.md's parameter table is stale: paste `fzm-navigator --list-params --markdown` "
         "between "
         "the markers";
}

TEST(NavParams, SpeedModeNames) {
  EXPECT_EQ(parse_speed_mode("steering_only"), SpeedMode::kConstant);
  EXPECT_EQ(parse_speed_mode("steering_velocity"), SpeedMode::kFuzzy);
  EXPECT_FALSE(parse_speed_mode("both").has_value());
  EXPECT_EQ(to_string(SpeedMode::kConstant), "steering_only");
}

}  // namespace
}  // namespace fzm::navigator
