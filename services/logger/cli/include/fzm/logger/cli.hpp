#pragma once
// The logger's `fzm` subcommands: record, log info|echo|export, echo,
// topics, replay (see fzm/app/cli_context.hpp for the contract).

#include <CLI/CLI.hpp>

#include "fzm/app/cli_context.hpp"

namespace fzm::logger {

void add_logger_commands(CLI::App& root, app::CliContext& context);

}  // namespace fzm::logger
