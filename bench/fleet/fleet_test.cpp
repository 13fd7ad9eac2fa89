// fzm-bench-fleet's scenario, without processes: it loads, names every robot
// and navigator in the lockstep, and keeps its robots apart and their goals
// out of reach within the run (so every run lasts exactly its steps).
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "fleet.hpp"
#include "fzm/sim/loader.hpp"

namespace {

namespace fleet = fzm::bench::fleet;

TEST(FleetScenario, LoadsWithEveryRobotAndParticipantInTheLockstep) {
  for (const int n : {1, 4, 16, 64}) {
    for (const auto d : {fleet::Deployment::kPerRobot, fleet::Deployment::kShared}) {
      const auto sc = fzm::sim::load_scenario_text(fleet::scenario_yaml(n, 200, d, 180, 10), "fleet", ".");
      ASSERT_EQ(sc.world.robots.size(), static_cast<std::size_t>(n));
      EXPECT_EQ(sc.wait_robots.size(), static_cast<std::size_t>(n));
      EXPECT_EQ(sc.wait_robots.back(), "r" + std::to_string(n));
      EXPECT_EQ(sc.wait_participants, fleet::participants(d, n));
      EXPECT_EQ(sc.end.step_limit, 200u);
      EXPECT_EQ(sc.goals.size(), static_cast<std::size_t>(n));
      EXPECT_DOUBLE_EQ(sc.clock.startup_timeout_s, 180);
      EXPECT_DOUBLE_EQ(sc.clock.step_timeout_s, 10);
    }
  }
  EXPECT_EQ(fleet::participants(fleet::Deployment::kPerRobot, 3),
            (std::vector<std::string>{"nav1", "nav2", "nav3"}));
  EXPECT_EQ(fleet::participants(fleet::Deployment::kShared, 3), (std::vector<std::string>{"navigator"}));
}

TEST(FleetScenario, RobotsApartAndGoalsOutOfReachAndOffEveryPath) {
  const std::uint64_t steps = 200;
  const fleet::Layout layout;
  const double reach = layout.max_speed_mps * layout.dt_s * static_cast<double>(steps);  // 6 m
  const auto placed = fleet::place(64, steps, layout);
  ASSERT_EQ(placed.size(), 64u);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const auto& a = placed[i];
    EXPECT_GT(std::hypot(a.goal_x - a.x, a.goal_y - a.y), reach + 1.0) << a.id;
    EXPECT_DOUBLE_EQ(a.goal_y, a.y) << a.id;  // straight east, in its own row
    for (std::size_t j = i + 1; j < placed.size(); ++j) {
      const auto& b = placed[j];
      EXPECT_GE(std::hypot(a.x - b.x, a.y - b.y), layout.row_spacing_m - 1e-9) << a.id << " " << b.id;
      // The next robot of a row starts beyond this one's goal.
      if (a.y == b.y) {
        EXPECT_GT(std::abs(b.x - a.x), a.goal_x - a.x + 1.0) << a.id << " " << b.id;
      }
    }
  }
}

TEST(FleetScenario, DeploymentNames) {
  EXPECT_EQ(fleet::deployment_from("per-robot"), fleet::Deployment::kPerRobot);
  EXPECT_EQ(fleet::deployment_from("shared"), fleet::Deployment::kShared);
  EXPECT_FALSE(fleet::deployment_from("both"));
  EXPECT_STREQ(fleet::to_string(fleet::Deployment::kPerRobot), "per-robot");
}

TEST(FleetFigures, RatesAndShares) {
  fleet::Figures f;
  f.robots = 4;
  f.steps = 101;
  f.wall_time_s = 2.0;
  f.stepping_wall_s = 1.0;
  f.barrier_wait_s = 0.25;
  f.cpu_s = 4.04;
  f.stepping_cpu_s = 2.0;
  EXPECT_DOUBLE_EQ(f.steps_per_s(), 50.5);
  EXPECT_DOUBLE_EQ(f.stepping_steps_per_s(), 100.0);
  EXPECT_DOUBLE_EQ(f.robot_steps_per_s(), 400.0);
  EXPECT_DOUBLE_EQ(f.cpu_us_per_robot_step(), 1e4);
  EXPECT_DOUBLE_EQ(*f.stepping_cpu_us_per_robot_step(), 5e3);
  EXPECT_DOUBLE_EQ(f.barrier_share(), 0.25);
  f.stepping_cpu_s.reset();
  EXPECT_FALSE(f.stepping_cpu_us_per_robot_step());
}

}  // namespace
