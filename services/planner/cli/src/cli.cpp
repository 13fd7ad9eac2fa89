#include "fzm/planner/cli.hpp"

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "fzm/planner/goal_command.hpp"
#include "fzm/planner/plan_command.hpp"

namespace fzm::planner {

namespace {

// "x,y" or "x,y,theta_deg" -> a pose (radians).
std::optional<Pose2> parse_pose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) {
    std::size_t used = 0;
    try {
      v.push_back(std::stod(part, &used));
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != part.size() || !std::isfinite(v.back())) return std::nullopt;
  }
  if (v.size() != 2 && v.size() != 3) return std::nullopt;
  return Pose2{v[0], v[1], v.size() == 3 ? geometry::deg2rad(v[2]) : 0.0};
}

}  // namespace

void add_planner_commands(CLI::App& root, app::CliContext& context) {
  auto options = std::make_shared<PlanCommandOptions>();
  CLI::App* plan =
      root.add_subcommand("plan", "Print the topological plan between two places of a map, offline");
  plan->add_option("--map", options->map_file, "Topological map file (YAML, docs/planner.md)")
      ->required()
      ->check(CLI::ExistingFile);
  plan->add_option("--from", options->from, "Start: PLACE, SECTOR/PLACE, SECTOR or SECTOR@x,y[,theta_deg]")
      ->required();
  plan->add_option("--to", options->to, "Goal, in the same forms as --from")->required();
  plan->add_option("--block", options->blocked, "Treat this gateway as closed (repeatable)");
  plan->add_flag("--details", options->details, "Also print each step's sector, target pose and cost");
  plan->add_flag("--prose", options->prose,
                 "Print the plan as one sentence in the chapter's words (section 5.3) instead of one step a line")
      ->excludes("--details");
  plan->callback(
      [options, &context] { context.exit_code = run_plan_command(*options, std::cout, std::cerr); });

  auto goal_options = std::make_shared<GoalCommandOptions>();
  auto pose_text = std::make_shared<std::string>();
  CLI::App* goal = root.add_subcommand(
      "goal", "Send a robot to a place (fzm/mission/request) and follow its mission status until it ends");
  goal->add_option("ROBOT", goal_options->robot, "Robot id")->required();
  goal->add_option("PLACE", goal_options->place,
                   "Goal: PLACE, SECTOR/PLACE, SECTOR or SECTOR@x,y[,theta_deg] (a sector with --pose)");
  goal->add_option("--pose", *pose_text, "x,y[,theta_deg]: a pose in PLACE's sector frame (m, m, degrees)");
  goal->add_option("--request-id", goal_options->request_id,
                   "Request id (default: from the clock and the pid)");
  goal->add_option("--timeout", goal_options->timeout_s, "Give up after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  goal->add_option("--discovery-timeout", goal_options->discovery_timeout_s,
                   "Wait this long for a planner to appear (s)")
      ->check(CLI::PositiveNumber);
  goal->add_flag("--cancel", goal_options->cancel, "Cancel the robot's mission instead");
  goal->add_option("--domain", goal_options->domain, "DDS domain (default: $FZM_DOMAIN, else 0)")
      ->check(CLI::Range(0, 232));
  goal->footer(
      "Exit codes: 0 arrived (or cancelled with --cancel), 1 failed, 2 usage, 3 cancelled, 4 no planner or "
      "timeout.");
  goal->callback([goal_options, pose_text, &context] {
    if (!goal_options->cancel && goal_options->place.empty()) {
      std::cerr << "fzm goal: PLACE is required (unless --cancel)\n";
      context.exit_code = kGoalUsage;
      return;
    }
    if (!pose_text->empty()) {
      const auto pose = parse_pose(*pose_text);
      if (!pose) {
        std::cerr << "fzm goal: --pose: expected x,y or x,y,theta_deg, got '" << *pose_text << "'\n";
        context.exit_code = kGoalUsage;
        return;
      }
      goal_options->pose = *pose;
    }
    context.exit_code = run_goal_command(*goal_options, std::cout, std::cerr);
  });
}

}  // namespace fzm::planner
