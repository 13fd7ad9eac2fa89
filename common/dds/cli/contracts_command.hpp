#pragma once
#include "fzm/cli/context.hpp"

namespace fzm::dds {
// `fzm contracts`: prints the topic catalogue (names, types, QoS, rates,
// publishers, subscribers); `--markdown` prints docs/topics.md.
void add_contracts_commands(CLI::App& root, cli::Context& context);
}  // namespace fzm::dds
