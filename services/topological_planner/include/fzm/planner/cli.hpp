#pragma once
// The planner's subcommands of `fzm` (contract: fzm/cli/context.hpp).

#include <CLI/CLI.hpp>

#include "fzm/cli/context.hpp"

namespace fzm::cli {

/// Adds `fzm plan --map FILE --from PLACE --to PLACE [--block GATEWAY]... [--details]`.
void add_planner_commands(CLI::App& root, Context& context);

}  // namespace fzm::cli
