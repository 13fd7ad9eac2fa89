// fzm: the user's entry point. Each area adds its own subcommands; see
// common/app/cli/include/fzm/app/cli_context.hpp for the contract.
#include <CLI/CLI.hpp>

#include "conform_command.hpp"
#include "contracts_command.hpp"
#include "fzm/app/cli_context.hpp"
#include "fzm/cli/run.hpp"
#include "fzm/fuzzy/cli.hpp"
#include "fzm/launcher/launch_cli.hpp"
#include "fzm/logger/cli.hpp"
#include "fzm/planner/cli.hpp"
#include "fzm/security/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fuzzymotion: hierarchical fuzzy motion planning over DDS", "fzm"};
  app.require_subcommand(1);
  fzm::app::CliContext context;
  fzm::dds::add_contracts_commands(app, context);
  fzm::conform::add_conform_commands(app, context);
  fzm::launcher::add_launch_commands(app, context);
  fzm::logger::add_logger_commands(app, context);
  fzm::planner::add_planner_commands(app, context);
  fzm::fuzzy::add_fuzzy_commands(app, context);
  fzm::cli::add_run_commands(app, context);
  fzm::security::add_security_commands(app, context);

  CLI11_PARSE(app, argc, argv);
  return context.exit_code;
}
