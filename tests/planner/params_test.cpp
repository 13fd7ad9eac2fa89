// fzm-planner's parameter file (config/planner.yaml): the shipped file is the
// built-in defaults, errors name the file, line and field, and
// docs/planner.md's table is the declaration's.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fzm/planner/params.hpp"

namespace fzm::planner {
namespace {

TEST(PlannerParams, ShippedFileIsTheDefaults) {
  const PlannerParams p = load_params(FZM_SOURCE_DIR "/config/planner.yaml");
  const PlannerParams d;
  EXPECT_EQ(p.execution.via_tolerance_m, d.execution.via_tolerance_m);
  EXPECT_EQ(p.execution.final_tolerance_m, d.execution.final_tolerance_m);
  EXPECT_EQ(p.execution.max_speed_mps, d.execution.max_speed_mps);
  EXPECT_EQ(p.execution.door_speed_mps, d.execution.door_speed_mps);
  EXPECT_EQ(p.execution.blocked_radius_m, d.execution.blocked_radius_m);
  EXPECT_EQ(p.execution.max_retries, d.execution.max_retries);
  EXPECT_EQ(p.execution.door_tolerance_m, d.execution.door_tolerance_m);
  EXPECT_EQ(p.execution.door_retries, d.execution.door_retries);
  EXPECT_EQ(p.execution.opening_approach_m, d.execution.opening_approach_m);
  EXPECT_EQ(p.execution.obstacle_dwell_s, d.execution.obstacle_dwell_s);
  EXPECT_EQ(p.execution.obstacle_clear_s, d.execution.obstacle_clear_s);
  EXPECT_EQ(p.execution.obstacle_speed_mps, d.execution.obstacle_speed_mps);
  EXPECT_EQ(p.execution.obstacle_depth_m, d.execution.obstacle_depth_m);
  EXPECT_EQ(p.execution.obstacle_radius_m, d.execution.obstacle_radius_m);
  EXPECT_EQ(p.execution.passage_margin_m, d.execution.passage_margin_m);
  EXPECT_EQ(p.max_replans, d.max_replans);
  const auto& f = p.execution.field;
  const auto& g = d.execution.field;
  EXPECT_EQ(f.attraction, g.attraction);
  EXPECT_EQ(f.repulsion, g.repulsion);
  EXPECT_EQ(f.influence_m, g.influence_m);
  EXPECT_EQ(f.robot_radius_m, g.robot_radius_m);
  EXPECT_EQ(f.step_m, g.step_m);
  EXPECT_EQ(f.subgoal_spacing_m, g.subgoal_spacing_m);
  EXPECT_EQ(f.goal_tolerance_m, g.goal_tolerance_m);
  EXPECT_EQ(f.stall_steps, g.stall_steps);
  EXPECT_EQ(f.stall_progress_m, g.stall_progress_m);
  EXPECT_EQ(f.grid_m, g.grid_m);
  EXPECT_EQ(f.max_steps, g.max_steps);
  EXPECT_NO_THROW(p.execution.validate());
}

TEST(PlannerParams, ReadsAndRefuses) {
  const PlannerParams p =
      parse_params("max_speed_mps: 0.8\nmax_replans: 3\npotential_field: {step_m: 0.02}\n", "p.yaml");
  EXPECT_EQ(p.execution.max_speed_mps, 0.8);
  EXPECT_EQ(p.max_replans, 3u);
  EXPECT_EQ(p.execution.field.step_m, 0.02);
  EXPECT_EQ(p.source, "p.yaml");
  try {
    parse_params("max_speed_mps: 0.8\npotential_field:\n  stepm: 1\n", "p.yaml");
    ADD_FAILURE();
  } catch (const ParamError& e) {
    EXPECT_STREQ(e.what(), "p.yaml:3: potential_field.stepm: unknown key");
  }
  EXPECT_THROW(parse_params("max_replans: -1\n", "p.yaml"), ParamError);
  EXPECT_THROW(parse_params("door_speed_mps: 0\n", "p.yaml"), ParamError);
  EXPECT_THROW(load_params("/nonexistent/planner.yaml"), ParamError);
}

TEST(PlannerParams, DocsTableIsTheDeclaration) {
  std::ifstream in(FZM_SOURCE_DIR "/docs/planner.md");
  ASSERT_TRUE(in);
  std::stringstream doc;
  doc << in.rdbuf();
  const auto block = config::generated_block(doc.str(), "planner parameters");
  ASSERT_TRUE(block.has_value()) << "docs/planner.md: no <!-- generated: planner parameters --> block";
  EXPECT_EQ(*block, config::markdown_table(param_list()))
      << "docs/planner.md's parameter table is stale: paste `fzm-planner --list-params --markdown` between "
         "the "
         "markers";
}

}  // namespace
}  // namespace fzm::planner
