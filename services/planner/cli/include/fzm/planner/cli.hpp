#pragma once
// The planner's subcommands of `fzm` (contract: fzm/app/cli_context.hpp).

#include <CLI/CLI.hpp>

#include "fzm/app/cli_context.hpp"

namespace fzm::planner {

/// Adds `fzm plan --map FILE --from PLACE --to PLACE [--block GATEWAY]... [--details]`.
void add_planner_commands(CLI::App& root, app::CliContext& context);

}  // namespace fzm::planner
