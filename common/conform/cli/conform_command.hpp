#pragma once
// `fzm conform ROLE -- COMMAND...`: the conformance kit on the command line
// (docs/conformance.md).

#include <CLI/CLI.hpp>

#include "fzm/app/cli_context.hpp"

namespace fzm::conform {

void add_conform_commands(CLI::App& root, app::CliContext& context);

}  // namespace fzm::conform
