#include "fzm/planner/cli.hpp"

#include <iostream>
#include <memory>

#include "fzm/planner/plan_command.hpp"

namespace fzm::cli {

void add_planner_commands(CLI::App& root, Context& context) {
  auto options = std::make_shared<planner::PlanCommandOptions>();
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
  plan->callback(
      [options, &context] { context.exit_code = planner::run_plan_command(*options, std::cout, std::cerr); });
}

}  // namespace fzm::cli
