#pragma once
#include "fzm/app/cli_context.hpp"

namespace fzm::dds {
// `fzm contracts`: prints the topic catalogue (names, types, QoS, rates,
// publishers, subscribers); `--markdown` prints docs/topics.md.
void add_contracts_commands(CLI::App& root, app::CliContext& context);
}  // namespace fzm::dds
