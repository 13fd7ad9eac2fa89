#pragma once
// The contract between `fzm` and the areas that give it subcommands.
//
// Each area (fuzzy, launcher, sim, planner, logger, ...) provides, in its own
// library, one function
//
//     void add_<area>_commands(CLI::App& root, fzm::app::CliContext& context);
//
// that adds its subcommands to `root`. A subcommand's callback does the work
// and stores its exit code in context.exit_code; it never calls exit(), so
// the parser and the commands stay testable. The work itself lives in a
// plain function taking options and streams, unit-tested without CLI11.

#include <CLI/CLI.hpp>

namespace fzm::app {

struct CliContext {
  int exit_code = 0;
};

}  // namespace fzm::app
