#pragma once
// `fzm security init|add|check` (docs/deploy.md, "DDS Security").

#include "fzm/app/cli_context.hpp"

namespace fzm::security {

void add_security_commands(CLI::App& root, app::CliContext& context);

}  // namespace fzm::security
